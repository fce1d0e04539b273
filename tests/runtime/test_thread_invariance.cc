// Results must not depend on the thread count: the golden frame extracted with 1, 2, 3 and 4
// threads gives bit-identical dense maps and features. Each layer is split into sub-calls of the
// same kernel on block-aligned ranges (codegen/emit/op_split.h), so no element's arithmetic
// changes with the split; this test is what holds that promise.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "platform/io/image_file.h"
#include "xfeat/extractor.h"
#include "tests/support/shared_data.h"
#include "xfeat_model.h"

namespace xfeat {
namespace {

struct Extraction {
  std::vector<float> heatmap, reliability, descriptor_map, feats, keypoint_logits;
  std::vector<float> xy, scores, descriptors;
  int count = 0;
};

std::vector<float> copy_of(const Extractor& ex, const ArenaTensor& t) {
  const float* p = ex.dense(t);
  return std::vector<float>(p, p + static_cast<size_t>(t.c) * t.h * t.w);
}

Extraction extract_with(int threads, const image::GrayImage& img) {
  ExtractorOptions options;
  options.threads = threads;
  Extractor extractor(model::default_graph(), options);
  EXPECT_EQ(extractor.threads(), threads);
  Features f;
  const Status s = extractor.extract(image::view_of(img), f);
  EXPECT_TRUE(s.is_ok()) << s.message();
  const GraphDesc& g = extractor.graph();
  Extraction r;
  r.heatmap = copy_of(extractor, g.heatmap);
  r.reliability = copy_of(extractor, g.reliability);
  r.descriptor_map = copy_of(extractor, g.descriptor_map);
  r.feats = copy_of(extractor, g.feats);
  r.keypoint_logits = copy_of(extractor, g.keypoint_logits);
  r.count = f.count;
  r.xy.assign(f.xy.data(), f.xy.data() + 2 * f.count);
  r.scores.assign(f.scores.data(), f.scores.data() + f.count);
  r.descriptors.assign(f.descriptors.data(), f.descriptors.data() + static_cast<size_t>(kDescriptorDim) * f.count);
  return r;
}

// Bitwise, so that -0.0 vs 0.0 or two NaNs would count as the difference they are.
bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

TEST(ThreadInvariance, GoldenFrameIsBitIdenticalAtOneToFourThreads) {
  XFEAT_REQUIRE_SHARED(path, "golden/tum_00.pgm");
  image::GrayImage img;
  const Status s = io::read_gray_image(path, &img);
  ASSERT_TRUE(s.is_ok()) << s.message();

  const Extraction one = extract_with(1, img);
  ASSERT_GT(one.count, 0);
  for (int threads = 2; threads <= 4; ++threads) {
    const Extraction many = extract_with(threads, img);
    EXPECT_TRUE(same_bits(one.feats, many.feats)) << threads << " threads: feats";
    EXPECT_TRUE(same_bits(one.keypoint_logits, many.keypoint_logits)) << threads << " threads: keypoint logits";
    EXPECT_TRUE(same_bits(one.reliability, many.reliability)) << threads << " threads: reliability";
    EXPECT_TRUE(same_bits(one.heatmap, many.heatmap)) << threads << " threads: heatmap";
    EXPECT_TRUE(same_bits(one.descriptor_map, many.descriptor_map)) << threads << " threads: descriptor map";
    ASSERT_EQ(one.count, many.count) << threads << " threads";
    EXPECT_TRUE(same_bits(one.xy, many.xy)) << threads << " threads: keypoints";
    EXPECT_TRUE(same_bits(one.scores, many.scores)) << threads << " threads: scores";
    EXPECT_TRUE(same_bits(one.descriptors, many.descriptors)) << threads << " threads: descriptors";
  }
}

}  // namespace
}  // namespace xfeat
