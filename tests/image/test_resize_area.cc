// AreaResizer against hand-worked answers, one case per OpenCV INTER_AREA method and its rounding.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "runtime/image/resize_area.h"

namespace xfeat::image {
namespace {

using Pixels = std::vector<uint8_t>;

Pixels resize(const Pixels& src, int w, int h, int dst_w, int dst_h) {
  Pixels dst(static_cast<size_t>(dst_w) * dst_h, 0xEE);
  const Status s = resize_area_u8(GrayView{src.data(), w, h, w}, dst.data(), dst_w, dst_h, dst_w);
  EXPECT_TRUE(s.is_ok()) << s.message();
  return dst;
}

TEST(ResizeArea, SameSizeCopies) {
  const Pixels src = {1, 2, 3, 4, 5, 6};
  EXPECT_EQ(resize(src, 3, 2, 3, 2), src);
}

TEST(ResizeArea, TwoByTwoRoundsHalfUp) {
  // 2x2 blocks; the top-left sums to 2, an exact half: OpenCV's 2x2 path gives (2 + 2) >> 2 = 1.
  const Pixels src = {0,  1,  1,  0,   //
                      1,  0,  0,  1,   //
                      10, 20, 30, 40,  //
                      50, 60, 70, 80};
  EXPECT_EQ(resize(src, 4, 4, 2, 2), (Pixels{1, 1, 35, 55}));
}

TEST(ResizeArea, OtherIntegerFactorsRoundHalfToEven) {
  // 2x1 boxes: 2.5 -> 2 and 4.5 -> 4 (round half to even, OpenCV's cvRound).
  EXPECT_EQ(resize({2, 3, 4, 5}, 4, 1, 2, 1), (Pixels{2, 4}));
  // 3x3 boxes: 6/9 -> 1, 27/9 -> 3.
  const Pixels row = {0, 1, 1, 1, 1, 0, 0, 0, 9};
  Pixels src;
  for (int y = 0; y < 3; ++y) src.insert(src.end(), row.begin(), row.end());
  EXPECT_EQ(resize(src, 9, 3, 3, 1), (Pixels{1, 1, 3}));
}

TEST(ResizeArea, FractionalShrinkWeighsPartialPixels) {
  // 6 -> 4: cells of 1.5 pixels, e.g. d1 = (0.5*30 + 1*60) / 1.5 = 50.
  EXPECT_EQ(resize({0, 30, 60, 90, 120, 150}, 6, 1, 4, 1), (Pixels{10, 50, 100, 140}));
  // 5x5 -> 2x2 on a horizontal ramp 0,10,..,40: d0 = (0 + 10 + 0.5*20) / 2.5 = 8,
  // d1 = (0.5*20 + 30 + 40) / 2.5 = 32.
  Pixels ramp;
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) ramp.push_back(static_cast<uint8_t>(10 * x));
  EXPECT_EQ(resize(ramp, 5, 5, 2, 2), (Pixels{8, 32, 8, 32}));
}

TEST(ResizeArea, IntegerEnlargeReplicatesPixels) {
  EXPECT_EQ(resize({10, 50}, 2, 1, 4, 1), (Pixels{10, 10, 50, 50}));
}

TEST(ResizeArea, FractionalEnlargeBlendsAcrossPixelBoundaries) {
  // 2 -> 3: the middle pixel straddles the boundary half-and-half.
  EXPECT_EQ(resize({10, 50}, 2, 1, 3, 1), (Pixels{10, 30, 50}));
  EXPECT_EQ(resize({10, 50}, 1, 2, 1, 3), (Pixels{10, 30, 50}));
  // 0.5 rounds up in OpenCV's fixed point.
  EXPECT_EQ(resize({0, 1}, 2, 1, 3, 1), (Pixels{0, 1, 1}));
}

TEST(ResizeArea, EnlargingOneAxisUsesTwoTapBlendOnBoth) {
  // 6x1 -> 3x2: once any axis grows OpenCV blends at most two source pixels per axis, so the
  // shrinking axis averages pairs: (3+7)/2, (1+9)/2, (5+2)/2 = 3.5 -> 4.
  EXPECT_EQ(resize({3, 7, 1, 9, 5, 2}, 6, 1, 3, 2), (Pixels{5, 5, 4, 5, 5, 4}));
}

TEST(ResizeArea, HonoursStridesOnBothSides) {
  const int w = 7, h = 5, dst_w = 3, dst_h = 2;
  Pixels packed(w * h);
  for (int i = 0; i < w * h; ++i) packed[i] = static_cast<uint8_t>(i * 37 % 251);
  const Pixels expected = resize(packed, w, h, dst_w, dst_h);

  const int src_stride = 11, dst_stride = 5;
  Pixels strided(src_stride * h, 0xAB);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) strided[y * src_stride + x] = packed[y * w + x];
  Pixels out(dst_stride * dst_h, 0xCD);
  AreaResizer resizer(w, h, dst_w, dst_h);
  ASSERT_TRUE(
      resizer.resize(GrayView{strided.data(), w, h, src_stride}, out.data(), dst_stride).is_ok());
  for (int y = 0; y < dst_h; ++y) {
    for (int x = 0; x < dst_w; ++x) EXPECT_EQ(out[y * dst_stride + x], expected[y * dst_w + x]);
    for (int x = dst_w; x < dst_stride; ++x)
      EXPECT_EQ(out[y * dst_stride + x], 0xCD) << "padding written";
  }
}

TEST(ResizeArea, ReusedResizerGivesSameResult) {
  // The enlarging method caches filtered rows between calls; a second image must not see them.
  const Pixels a = {0, 100, 200, 50, 150, 250};
  const Pixels b = {9, 8, 7, 6, 5, 4};
  AreaResizer resizer(3, 2, 5, 3);
  Pixels out_a(15), out_b(15);
  ASSERT_TRUE(resizer.resize(GrayView{a.data(), 3, 2, 3}, out_a.data(), 5).is_ok());
  ASSERT_TRUE(resizer.resize(GrayView{b.data(), 3, 2, 3}, out_b.data(), 5).is_ok());
  EXPECT_EQ(out_a, resize(a, 3, 2, 5, 3));
  EXPECT_EQ(out_b, resize(b, 3, 2, 5, 3));
}

TEST(ResizeArea, RejectsBadArguments) {
  const Pixels src(12, 1);
  Pixels dst(4);
  EXPECT_FALSE(AreaResizer(0, 3, 2, 2).status().is_ok());
  EXPECT_FALSE(resize_area_u8(GrayView{src.data(), 4, 3, 4}, dst.data(), 0, 2, 2).is_ok());
  AreaResizer resizer(4, 3, 2, 2);
  ASSERT_TRUE(resizer.status().is_ok());
  const Status wrong_size = resizer.resize(GrayView{src.data(), 3, 4, 3}, dst.data(), 2);
  EXPECT_FALSE(wrong_size.is_ok());
  EXPECT_NE(std::string(wrong_size.message()).find("3x4"), std::string::npos)
      << wrong_size.message();
  EXPECT_FALSE(resizer.resize(GrayView{nullptr, 4, 3, 4}, dst.data(), 2).is_ok());
  EXPECT_FALSE(resizer.resize(GrayView{src.data(), 4, 3, 2}, dst.data(), 2).is_ok())
      << "short stride";
}

}  // namespace
}  // namespace xfeat::image
