// End to end against the golden references: the network's maps of each golden image
// (keypoint_logits, reliability, feats) through the kernels that make the heatmap and the
// normalised descriptor map, then SparseKeypointSelector, compared with keypoints.npy,
// scores.npy and descriptors.npy. Tolerances from golden/README.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "platform/io/npy.h"
#include "runtime/kernels/generic/kernels.h"
#include "runtime/postprocess/sparse_keypoints.h"
#include "tests/support/shared_data.h"

namespace xfeat {
namespace {

constexpr int kNetW = 480, kNetH = 352, kFrameH = 360;
constexpr int kTopK = 4096;
constexpr float kThreshold = 0.05f;
constexpr double kMinCommonFraction = 0.995;
constexpr float kMaxDescriptorDiff = 1e-4f;

class SparseKeypointsGolden : public ::testing::TestWithParam<const char*> {};

std::string golden_file(const std::string& name, const char* file) {
  return "golden/" + name + "/" + file;
}

::testing::AssertionResult load(const std::string& path, std::vector<int64_t> shape,
                                io::NpyArray* out) {
  const Status s = io::read_npy(path, out);
  if (!s) return ::testing::AssertionFailure() << s.message();
  if (!shape.empty() && out->shape != shape) return ::testing::AssertionFailure() << path << ": unexpected shape";
  return ::testing::AssertionSuccess();
}

TEST_P(SparseKeypointsGolden, MatchesReference) {
  const std::string name = GetParam();
  XFEAT_REQUIRE_SHARED(logits_path, golden_file(name, "keypoint_logits.npy"));
  XFEAT_REQUIRE_SHARED(reliability_path, golden_file(name, "reliability.npy"));
  XFEAT_REQUIRE_SHARED(feats_path, golden_file(name, "feats.npy"));
  XFEAT_REQUIRE_SHARED(keypoints_path, golden_file(name, "keypoints.npy"));
  XFEAT_REQUIRE_SHARED(scores_path, golden_file(name, "scores.npy"));
  XFEAT_REQUIRE_SHARED(descriptors_path, golden_file(name, "descriptors.npy"));

  const int cells_w = kNetW / kCellSize, cells_h = kNetH / kCellSize;
  io::NpyArray logits, reliability, feats, ref_xy, ref_scores, ref_desc;
  ASSERT_TRUE(load(logits_path, {kDescriptorDim + 1, cells_h, cells_w}, &logits));
  ASSERT_TRUE(load(reliability_path, {1, cells_h, cells_w}, &reliability));
  ASSERT_TRUE(load(feats_path, {kDescriptorDim, cells_h, cells_w}, &feats));
  ASSERT_TRUE(load(keypoints_path, {}, &ref_xy));
  ASSERT_TRUE(load(scores_path, {}, &ref_scores));
  ASSERT_TRUE(load(descriptors_path, {}, &ref_desc));
  const int ref_n = static_cast<int>(ref_scores.size());
  ASSERT_EQ(ref_xy.shape, (std::vector<int64_t>{ref_n, 2}));
  ASSERT_EQ(ref_desc.shape, (std::vector<int64_t>{ref_n, kDescriptorDim}));

  std::vector<float> heat(kNetW * kNetH), descriptor_map(feats.f32.size());
  kernels::f32_softmax_heatmap8__generic(cells_h, cells_w, logits.f32.data(), heat.data(), 0, cells_h);
  kernels::f32_l2norm_channels__generic(kDescriptorDim, cells_w * cells_h, feats.f32.data(),
                                        descriptor_map.data(), 0, cells_w * cells_h);

  SparseKeypointSelector selector(kNetW, kNetH, kTopK);
  std::vector<float> xy(2 * kTopK), scores(kTopK), desc(kDescriptorDim * kTopK);
  const float scale_y = static_cast<float>(static_cast<double>(kFrameH) / kNetH);
  const SparseMaps maps{heat.data(), reliability.f32.data(), descriptor_map.data(), kNetW, kNetH};
  const int n = selector.select(maps, kThreshold, kTopK, 1.0f, scale_y, xy.data(), scores.data(),
                                desc.data());
  EXPECT_EQ(selector.dropped_candidates(), 0);

  // Match by network pixel: positions are integers times the scale.
  auto pixel_of = [&](float x, float y) {
    return std::make_pair(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y / scale_y)));
  };
  std::map<std::pair<int, int>, int> ref_index;
  for (int i = 0; i < ref_n; ++i) ref_index[pixel_of(ref_xy.f32[2 * i], ref_xy.f32[2 * i + 1])] = i;

  int common = 0, same_rank = 0;
  float worst_xy = 0.0f, worst_score = 0.0f, worst_desc = 0.0f;
  for (int k = 0; k < n; ++k) {
    const auto it = ref_index.find(pixel_of(xy[2 * k], xy[2 * k + 1]));
    if (it == ref_index.end()) continue;
    const int r = it->second;
    ++common;
    same_rank += r == k;
    worst_xy = std::max({worst_xy, std::fabs(xy[2 * k] - ref_xy.f32[2 * r]),
                         std::fabs(xy[2 * k + 1] - ref_xy.f32[2 * r + 1])});
    worst_score = std::max(worst_score, std::fabs(scores[k] - ref_scores.f32[r]));
    for (int c = 0; c < kDescriptorDim; ++c) {
      worst_desc = std::max(worst_desc, std::fabs(desc[k * kDescriptorDim + c] -
                                                  ref_desc.f32[r * kDescriptorDim + c]));
    }
  }

  const double common_fraction = static_cast<double>(common) / std::max(std::max(n, ref_n), 1);
  std::cout << "[ golden   ] " << name << ": keypoints " << n << " (reference " << ref_n
            << "), common " << common << " (" << 100.0 * common_fraction << "%), same rank "
            << same_rank << ", max |dxy| " << worst_xy << ", max |dscore| " << worst_score
            << ", max |ddesc| " << worst_desc << std::endl;
  RecordProperty("keypoints", n);
  RecordProperty("reference_keypoints", ref_n);
  RecordProperty("common", common);
  RecordProperty("same_rank", same_rank);
  RecordProperty("max_score_diff", std::to_string(worst_score));
  RecordProperty("max_descriptor_diff", std::to_string(worst_desc));

  EXPECT_GE(common_fraction, kMinCommonFraction);
  EXPECT_EQ(worst_xy, 0.0f);
  EXPECT_LE(worst_desc, kMaxDescriptorDiff);
  EXPECT_LE(worst_score, 1e-5f);
}

INSTANTIATE_TEST_SUITE_P(AllImages, SparseKeypointsGolden,
                         ::testing::Values("graffiti_1", "graffiti_2", "tum_00", "tum_05",
                                           "scannet_a", "scannet_b"));

}  // namespace
}  // namespace xfeat
