// f32_resize_bilinear_scaled__generic: PyTorch's F.interpolate(scale_factor=...) numbers on small
// cases, then a naive exact-arithmetic reference at XFeat*'s shapes (480x360 frames at 0.6 and 1.3)
// and the identity with ratio 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/naive_reference.h"
#include "tests/kernels/torch_expected_star.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

std::string shape(int c, int in_h, int in_w, double scale) {
  char text[96];
  std::snprintf(text, sizeof(text), "resize_scaled c=%d %dx%d by %g", c, in_h, in_w, scale);
  return text;
}

// torch's output size for a scale factor: floor(in * s) in double.
int scaled_size(int in, double scale) { return static_cast<int>(std::floor(in * scale)); }
float ratio_of(double scale) { return static_cast<float>(1.0 / scale); }

// Same tolerance as the size-given resize against torch (ATen's AVX2 build fuses multiply-adds).
constexpr float kTorchTolerance = 1e-6f;

template <size_t N>
void expect_matches_torch(int c, int in_h, int in_w, double scale, const float (&expected)[N]) {
  const int out_h = scaled_size(in_h, scale), out_w = scaled_size(in_w, scale);
  ASSERT_EQ(N, static_cast<size_t>(c) * out_h * out_w) << shape(c, in_h, in_w, scale);
  const std::vector<float> in = pattern(static_cast<size_t>(c) * in_h * in_w);
  GuardedBuffer out(N, kOutputGuard);
  f32_resize_bilinear_scaled__generic(c, in_h, in_w, in.data(), out_h, out_w, ratio_of(scale), ratio_of(scale),
                                      out.data(), 0, out_h);
  ASSERT_TRUE(out.guards_intact()) << shape(c, in_h, in_w, scale);
  for (size_t i = 0; i < N; ++i)
    ASSERT_NEAR(out[i], expected[i], kTorchTolerance) << shape(c, in_h, in_w, scale) << " at " << i;
}

TEST(F32ResizeBilinearScaledGeneric, MatchesTorchScaleFactor) {
  expect_matches_torch(1, 10, 15, 0.6, torch_expected::kResizeScaled1x10x15By0_6);
  expect_matches_torch(1, 7, 11, 0.6, torch_expected::kResizeScaled1x7x11By0_6);
  expect_matches_torch(2, 5, 7, 1.3, torch_expected::kResizeScaled2x5x7By1_3);
}

void expect_matches_reference(int c, int in_h, int in_w, double scale) {
  const int out_h = scaled_size(in_h, scale), out_w = scaled_size(in_w, scale);
  std::mt19937 rng(kSeed);
  GuardedBuffer in(static_cast<size_t>(c) * in_h * in_w);
  fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
  GuardedBuffer out(static_cast<size_t>(c) * out_h * out_w, kOutputGuard);
  f32_resize_bilinear_scaled__generic(c, in_h, in_w, in.data(), out_h, out_w, ratio_of(scale), ratio_of(scale),
                                      out.data(), 0, out_h);
  ASSERT_TRUE(out.guards_intact()) << shape(c, in_h, in_w, scale);
  std::vector<double> ref;
  reference::resize_bilinear_with_ratio(c, in_h, in_w, in.data(), out_h, out_w, ratio_of(scale), ratio_of(scale), ref);
  for (size_t i = 0; i < ref.size(); ++i)
    ASSERT_NEAR(out[i], ref[i], 1e-6) << shape(c, in_h, in_w, scale) << " at " << i;
}

TEST(F32ResizeBilinearScaledGeneric, XFeatStarShapes) {
  expect_matches_reference(1, 360, 480, 0.6);  // -> 216x288
  expect_matches_reference(1, 360, 480, 1.3);  // -> 468x624: the last outputs read past in - 1 and clamp
}

TEST(F32ResizeBilinearScaledGeneric, OddSizesAndScales) {
  for (int in_size : {1, 2, 3, 7, 13})
    for (double scale : {0.5, 0.6, 0.75, 1.3, 2.0, 3.7}) {
      if (scaled_size(in_size, scale) < 1) continue;
      expect_matches_reference(2, in_size, in_size + 3, scale);
      if (HasFatalFailure()) return;
    }
}

TEST(F32ResizeBilinearScaledGeneric, RatioOneIsACopy) {
  std::mt19937 rng(kSeed);
  GuardedBuffer in(3 * 7 * 9);
  fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
  GuardedBuffer out(in.size(), kOutputGuard);
  f32_resize_bilinear_scaled__generic(3, 7, 9, in.data(), 7, 9, 1.0f, 1.0f, out.data(), 0, 7);
  ASSERT_TRUE(out.guards_intact());
  for (size_t i = 0; i < in.size(); ++i) ASSERT_EQ(out[i], in[i]) << "at " << i;
}

}  // namespace
}  // namespace xfeat::kernels
