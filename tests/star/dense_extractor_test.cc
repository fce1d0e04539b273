// DenseExtractor on the generated dense graphs: the shapes detect_and_compute_dense gives a
// 480x360 frame, the 20%/80% top-k split, the order and positions of the points against the
// graphs' own dense outputs, and its errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "runtime/star/dense_extractor.h"
#include "tests/star/test_frame.h"
#include "xfeat_model.h"

namespace xfeat {
namespace {

TEST(DenseGraphs, ScaleAndResize32Sizes) {
  const StarModelDesc model = model::default_star_model();
  const DenseGraphDesc& lo = *model.downscaled;
  const DenseGraphDesc& hi = *model.upscaled;
  if (lo.frame_w != 480 || lo.frame_h != 360) GTEST_SKIP() << "sizes checked for 480x360 builds";
  // F.interpolate(scale_factor): floor(480 * 0.6) x floor(360 * 0.6), then resize32.
  EXPECT_EQ(lo.scaled_w, 288);
  EXPECT_EQ(lo.scaled_h, 216);
  EXPECT_EQ(lo.net_w, 288);
  EXPECT_EQ(lo.net_h, 192);
  EXPECT_EQ(hi.scaled_w, 624);
  EXPECT_EQ(hi.scaled_h, 468);
  EXPECT_EQ(hi.net_w, 608);
  EXPECT_EQ(hi.net_h, 448);
  EXPECT_EQ(lo.scale, 0.6f);
  EXPECT_EQ(hi.scale, 1.3f);
  EXPECT_EQ(lo.inv_scale, static_cast<float>(1.0 / 0.6));
  EXPECT_EQ(hi.resize_ratio_x, static_cast<float>(624.0 / 608.0));
  EXPECT_EQ(hi.resize_ratio_y, static_cast<float>(468.0 / 448.0));
  for (const DenseGraphDesc* g : {&lo, &hi}) {
    EXPECT_EQ(g->feats.c, 64);
    EXPECT_EQ(g->feats.h, g->net_h / 8);
    EXPECT_EQ(g->feats.w, g->net_w / 8);
    EXPECT_EQ(g->reliability.c, 1);
  }
  // At 480x360 both levels keep every cell: 36 x 24 of 2000, 76 x 56 of 8000.
  DenseExtractor extractor(model);
  EXPECT_EQ(extractor.capacity(), 36 * 24 + 76 * 56);
}

TEST(DenseExtractor, TopKSplitsTwentyEighty) {
  DenseExtractor extractor(model::default_star_model(), 1000);  // int(1000 * 0.2) = 200, int(1000 * 0.8) = 800
  ASSERT_EQ(extractor.capacity(), 1000);
  const image::GrayImage frame = testing::textured_frame(extractor.frame_width(), extractor.frame_height());
  DenseFeatures points(extractor.capacity());
  ASSERT_TRUE(extractor.extract(image::view_of(frame), &points).is_ok());
  EXPECT_EQ(points.count, 1000);
  for (int i = 0; i < points.count; ++i)
    EXPECT_EQ(points.inv_scale[i], extractor.graph(i < 200 ? 0 : 1).inv_scale) << i;
}

// The points of one level, rebuilt from that graph's dense outputs: descending reliability,
// positions cell * 8 * ratio / scale, descriptors the cell's feats.
void expect_level_points(DenseExtractor& extractor, const image::GrayImage& frame, const DenseFeatures& points,
                         int level, int first, int count) {
  ASSERT_TRUE(extractor.run_level(level, image::view_of(frame)).is_ok());
  const DenseGraphDesc& g = extractor.graph(level);
  const float* rel = extractor.dense(g.reliability);
  const float* feats = extractor.dense(g.feats);
  const int w = g.reliability.w, cells = g.reliability.h * g.reliability.w;
  std::vector<bool> seen(cells, false);
  float previous = INFINITY;
  for (int k = first; k < first + count; ++k) {
    const float x = points.xy[2 * k], y = points.xy[2 * k + 1];
    // Invert the position to the cell, then check the forward arithmetic is exact.
    const int cx = static_cast<int>(std::lround(x * g.scale / g.resize_ratio_x / 8));
    const int cy = static_cast<int>(std::lround(y * g.scale / g.resize_ratio_y / 8));
    ASSERT_TRUE(cx >= 0 && cx < w && cy >= 0 && cy < g.reliability.h) << "level " << level << " point " << k;
    const int cell = cy * w + cx;
    EXPECT_EQ(x, static_cast<float>(cx * 8) * g.resize_ratio_x / g.scale);
    EXPECT_EQ(y, static_cast<float>(cy * 8) * g.resize_ratio_y / g.scale);
    EXPECT_FALSE(seen[cell]) << "cell " << cell << " twice";
    seen[cell] = true;
    EXPECT_LE(rel[cell], previous) << "not sorted by reliability at point " << k;
    EXPECT_GT(rel[cell], 0.0f);
    EXPECT_LT(rel[cell], 1.0f + 1e-6f);
    previous = rel[cell];
    for (int c = 0; c < 64; ++c)
      ASSERT_EQ(points.descriptors[static_cast<size_t>(k) * 64 + c], feats[static_cast<size_t>(c) * cells + cell]);
  }
}

TEST(DenseExtractor, PointsFollowEachLevelsOutputs) {
  DenseExtractor extractor(model::default_star_model());
  const image::GrayImage frame = testing::textured_frame(extractor.frame_width(), extractor.frame_height(), 7);
  DenseFeatures points(extractor.capacity());
  ASSERT_TRUE(extractor.extract(image::view_of(frame), &points).is_ok());
  ASSERT_EQ(points.count, extractor.capacity());
  const DenseGraphDesc& lo = extractor.graph(0);
  const int n_lo = lo.reliability.h * lo.reliability.w;
  expect_level_points(extractor, frame, points, 0, 0, std::min(n_lo, 2000));
  expect_level_points(extractor, frame, points, 1, std::min(n_lo, 2000), points.count - std::min(n_lo, 2000));
}

TEST(DenseExtractor, RejectsWrongFramesAndSmallOutputs) {
  DenseExtractor extractor(model::default_star_model());
  const image::GrayImage small = testing::textured_frame(extractor.frame_width() / 2, extractor.frame_height());
  DenseFeatures points(extractor.capacity());
  EXPECT_FALSE(extractor.extract(image::view_of(small), &points).is_ok());
  const image::GrayImage frame = testing::textured_frame(extractor.frame_width(), extractor.frame_height());
  DenseFeatures too_few(extractor.capacity() - 1);
  EXPECT_FALSE(extractor.extract(image::view_of(frame), &too_few).is_ok());
  EXPECT_FALSE(extractor.extract(image::view_of(frame), nullptr).is_ok());
  EXPECT_FALSE(extractor.run_level(2, image::view_of(frame)).is_ok());
  StarModelDesc empty{nullptr, nullptr, nullptr};
  DenseExtractor broken(empty);
  EXPECT_FALSE(broken.extract(image::view_of(frame), &points).is_ok());
}

}  // namespace
}  // namespace xfeat
