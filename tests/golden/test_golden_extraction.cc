// End to end against the reference pipeline: every golden image through the generated graph and
// the extractor, at the tolerances of ../shared/golden/README.md. Prints the worst case per image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>

#include "platform/io/image_file.h"
#include "platform/io/npy.h"
#include "xfeat/extractor.h"
#include "tests/support/shared_data.h"
#include "xfeat_model.h"

namespace xfeat {
namespace {

constexpr double kDenseTolerance = 1e-3;       // network maps, max abs diff
constexpr double kDescriptorTolerance = 1e-4;  // descriptors of common keypoints, max abs diff
constexpr double kCommonFraction = 0.995;      // keypoints in common, by position

io::NpyArray load(const std::string& path) {
  io::NpyArray a;
  Status s = io::read_npy(path, &a);
  EXPECT_TRUE(s.is_ok()) << s.message();
  return a;
}

double max_abs_diff(const float* a, const std::vector<float>& b) {
  double worst = 0;
  for (size_t i = 0; i < b.size(); ++i) worst = std::max(worst, std::fabs(double(a[i]) - b[i]));
  return worst;
}

// Keypoint positions are exact multiples of the frame scale: a key of rounded coordinates finds
// the same keypoint in both sets without a tolerance search.
std::pair<long, long> position_key(float x, float y) { return {std::lround(x * 64.0), std::lround(y * 64.0)}; }

class GoldenImage : public ::testing::TestWithParam<const char*> {};

TEST_P(GoldenImage, MatchesReference) {
  const std::string name = GetParam();
  XFEAT_REQUIRE_SHARED(dir, "golden/" + name);
  image::GrayImage img;
  Status s = io::read_gray_image(dir + ".pgm", &img);
  ASSERT_TRUE(s.is_ok()) << s.message();

  Extractor extractor(model::default_graph());
  ASSERT_EQ(img.width, extractor.frame_width());
  ASSERT_EQ(img.height, extractor.frame_height());
  Features features;
  s = extractor.extract(image::view_of(img), features);
  ASSERT_TRUE(s.is_ok()) << s.message();

  // Dense maps straight out of the arena.
  const GraphDesc& g = extractor.graph();
  const double feats = max_abs_diff(extractor.dense(g.feats), load(dir + "/feats.npy").f32);
  const double logits = max_abs_diff(extractor.dense(g.keypoint_logits), load(dir + "/keypoint_logits.npy").f32);
  const double rel = max_abs_diff(extractor.dense(g.reliability), load(dir + "/reliability.npy").f32);
  EXPECT_LE(feats, kDenseTolerance);
  EXPECT_LE(logits, kDenseTolerance);
  EXPECT_LE(rel, kDenseTolerance);

  // Sparse keypoints: sets equal by position, descriptors of common keypoints.
  const io::NpyArray kp = load(dir + "/keypoints.npy");
  const io::NpyArray sc = load(dir + "/scores.npy");
  const io::NpyArray desc = load(dir + "/descriptors.npy");
  const int n_ref = static_cast<int>(kp.shape[0]);
  std::map<std::pair<long, long>, int> ours;
  for (int i = 0; i < features.count; ++i) ours[position_key(features.xy[2 * i], features.xy[2 * i + 1])] = i;
  int common = 0;
  double desc_worst = 0, score_worst = 0;
  for (int r = 0; r < n_ref; ++r) {
    auto it = ours.find(position_key(kp.f32[2 * r], kp.f32[2 * r + 1]));
    if (it == ours.end()) continue;
    ++common;
    const int i = it->second;
    score_worst = std::max(score_worst, std::fabs(double(features.scores[i]) - sc.f32[r]));
    for (int d = 0; d < kDescriptorDim; ++d)
      desc_worst = std::max(desc_worst, std::fabs(double(features.descriptors[i * kDescriptorDim + d]) -
                                                  desc.f32[r * kDescriptorDim + d]));
  }
  const double fraction = double(common) / std::max(n_ref, features.count);
  std::printf("golden %-10s dense max|d| feats %.2e logits %.2e reliability %.2e | keypoints %d ours / %d ref, "
              "%.2f%% common | descriptors max|d| %.2e | scores max|d| %.2e\n",
              name.c_str(), feats, logits, rel, features.count, n_ref, 100.0 * fraction, desc_worst, score_worst);
  EXPECT_GE(fraction, kCommonFraction);
  EXPECT_LE(desc_worst, kDescriptorTolerance);
}

INSTANTIATE_TEST_SUITE_P(AllGoldens, GoldenImage,
                         ::testing::Values("graffiti_1", "graffiti_2", "tum_00", "tum_05", "scannet_a", "scannet_b"));

}  // namespace
}  // namespace xfeat
