// f32_resize_bilinear__neon_x4 and f32_resize_bilinear_scaled__neon_x4 against the generic kernels
// (aarch64 only): bit for bit (kernels_neon.h), on random odd shapes (every column tail, chunk and
// row-block boundaries, up- and downscales, both gathers) and on XFeat's and XFeat*'s resizes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/kernel_test_data.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

std::string shape(int c, int in_h, int in_w, int out_h, int out_w, float ratio_y, float ratio_x) {
  char text[128];
  std::snprintf(text, sizeof(text), "c=%d %dx%d -> %dx%d ratio %.9g x %.9g", c, in_h, in_w, out_h, out_w, ratio_y,
                ratio_x);
  return text;
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// ratio 0: the size-given kernels (ratio in / out).
void compare(int c, int in_h, int in_w, int out_h, int out_w, float ratio_y, float ratio_x, uint32_t seed) {
  const std::string what = shape(c, in_h, in_w, out_h, out_w, ratio_y, ratio_x) + " seed " + std::to_string(seed);
  std::mt19937 rng(seed);
  GuardedBuffer in(static_cast<size_t>(c) * in_h * in_w);  // NaN guards: a read past the tensor shows
  fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
  const size_t n = static_cast<size_t>(c) * out_h * out_w;
  GuardedBuffer expected(n, kOutputGuard), got(n, kOutputGuard);
  // The NEON kernel in two row ranges (the threads' split), cut off the middle: the same bits.
  const int cut = out_h / 3;
  if (ratio_y == 0.0f) {
    f32_resize_bilinear__generic(c, in_h, in_w, in.data(), out_h, out_w, expected.data(), 0, out_h);
    f32_resize_bilinear__neon_x4(c, in_h, in_w, in.data(), out_h, out_w, got.data(), 0, cut);
    f32_resize_bilinear__neon_x4(c, in_h, in_w, in.data(), out_h, out_w, got.data(), cut, out_h);
  } else {
    f32_resize_bilinear_scaled__generic(c, in_h, in_w, in.data(), out_h, out_w, ratio_y, ratio_x, expected.data(), 0,
                                        out_h);
    f32_resize_bilinear_scaled__neon_x4(c, in_h, in_w, in.data(), out_h, out_w, ratio_y, ratio_x, got.data(), 0, cut);
    f32_resize_bilinear_scaled__neon_x4(c, in_h, in_w, in.data(), out_h, out_w, ratio_y, ratio_x, got.data(), cut,
                                        out_h);
  }
  ASSERT_TRUE(got.guards_intact()) << what;
  for (size_t i = 0; i < n; ++i) {
    const size_t x = i % out_w, y = i / out_w % out_h, ch = i / (static_cast<size_t>(out_w) * out_h);
    ASSERT_TRUE(same_bits(got[i], expected[i]))
        << what << " at channel " << ch << " row " << y << " column " << x << ": neon " << got[i] << " generic "
        << expected[i] << " (differ by " << std::fabs(got[i] - expected[i]) << "; kernels_neon.h)";
  }
}

// F.interpolate(scale_factor=s): output floor(in * s), ratio float(1 / s).
void compare_scaled(int c, int in_h, int in_w, double scale, uint32_t seed) {
  const int out_h = static_cast<int>(std::floor(in_h * scale)), out_w = static_cast<int>(std::floor(in_w * scale));
  if (out_h < 1 || out_w < 1) return;
  const float ratio = static_cast<float>(1.0 / scale);
  compare(c, in_h, in_w, out_h, out_w, ratio, ratio, seed);
}

TEST(F32ResizeBilinearNeon, OddSizes) {
  uint32_t seed = kSeed;
  for (int in_size : {1, 2, 3, 5, 8, 9, 13})
    for (int out_size : {1, 2, 3, 4, 5, 6, 7, 9, 16, 17, 26}) {
      compare(2, in_size, in_size + 4, out_size, out_size + 1, 0.0f, 0.0f, seed++);
      compare(1, out_size, in_size, in_size + 1, out_size + 2, 0.0f, 0.0f, seed++);
      if (HasFatalFailure()) return;
    }
}

TEST(F32ResizeBilinearNeon, ScaleFactors) {
  uint32_t seed = kSeed;
  // Below 0.5 the ratio passes 2 and groups fall back to lane loads; 1.3 and 3.7 read past in - 1
  // and clamp.
  for (double scale : {0.2, 0.3, 0.45, 0.5, 0.6, 0.75, 1.0, 1.3, 2.0, 3.7})
    for (int in_size : {1, 2, 7, 13, 40}) {
      compare_scaled(3, in_size, in_size + 5, scale, seed++);
      if (HasFatalFailure()) return;
    }
}

TEST(F32ResizeBilinearNeon, ChunkAndRowBlockBoundaries) {
  // Output widths around the 128-column chunks, heights around the 128-row blocks.
  uint32_t seed = kSeed;
  for (int out_w : {127, 128, 129, 131, 256, 261})
    for (int out_h : {127, 128, 129, 300}) {
      compare(1, 37, 101, out_h, out_w, 0.0f, 0.0f, seed++);
      compare(1, 311, 203, out_h, out_w, 0.0f, 0.0f, seed++);
      if (HasFatalFailure()) return;
    }
}

TEST(F32ResizeBilinearNeon, RandomShapes) {
  std::mt19937 rng(kSeed);
  std::uniform_int_distribution<int> size(1, 90), channels(1, 5);
  std::uniform_real_distribution<float> ratio(0.1f, 3.0f);
  for (int trial = 0; trial < 200; ++trial) {
    const int c = channels(rng), in_h = size(rng), in_w = size(rng), out_h = size(rng), out_w = size(rng);
    if (trial % 2 == 0)
      compare(c, in_h, in_w, out_h, out_w, 0.0f, 0.0f, kSeed + trial);
    else
      compare(c, in_h, in_w, out_h, out_w, ratio(rng), ratio(rng), kSeed + trial);
    if (HasFatalFailure()) return;
  }
}

TEST(F32ResizeBilinearNeon, XFeatShapes) {
  compare(1, 360, 480, 352, 480, 0.0f, 0.0f, kSeed);  // the frame to the network's multiple of 32
  compare(64, 22, 30, 44, 60, 0.0f, 0.0f, kSeed);     // block4 up to block3's 1/8 resolution
  compare(64, 11, 15, 44, 60, 0.0f, 0.0f, kSeed);     // block5
}

TEST(F32ResizeBilinearNeon, XFeatStarShapes) {
  compare_scaled(1, 360, 480, 0.6, kSeed);        // -> 216x288
  compare_scaled(1, 360, 480, 1.3, kSeed);        // -> 468x624
  compare(1, 216, 288, 192, 288, 0.0f, 0.0f, kSeed);  // then to multiples of 32
  compare(1, 468, 624, 448, 608, 0.0f, 0.0f, kSeed);
}

}  // namespace
}  // namespace xfeat::kernels
