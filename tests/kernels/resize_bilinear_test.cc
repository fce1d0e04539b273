// f32_resize_bilinear__generic: PyTorch's numbers on small cases, then the naive exact-arithmetic
// reference at the XFeat shapes (frame 360 -> 352 rows, 22x30 and 11x15 -> 44x60) and odd sizes.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/naive_reference.h"
#include "tests/kernels/torch_expected.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

std::string shape(int c, int in_h, int in_w, int out_h, int out_w) {
  char text[96];
  std::snprintf(text, sizeof(text), "resize c=%d %dx%d -> %dx%d", c, in_h, in_w, out_h, out_w);
  return text;
}

// ATen's AVX2 build fuses multiply-adds (and accumulates one-channel resizes in double), the
// generic kernel does neither: they differ by an ulp or two. Values here are in [-1, 1].
constexpr float kTorchTolerance = 1e-6f;

template <size_t N>
void expect_matches_torch(int c, int in_h, int in_w, int out_h, int out_w, const float (&expected)[N]) {
  ASSERT_EQ(N, static_cast<size_t>(c) * out_h * out_w);
  const std::vector<float> in = pattern(static_cast<size_t>(c) * in_h * in_w);
  GuardedBuffer out(N, kOutputGuard);
  f32_resize_bilinear__generic(c, in_h, in_w, in.data(), out_h, out_w, out.data(), 0, out_h);
  ASSERT_TRUE(out.guards_intact()) << shape(c, in_h, in_w, out_h, out_w);
  for (size_t i = 0; i < N; ++i) {
    ASSERT_NEAR(out[i], expected[i], kTorchTolerance) << shape(c, in_h, in_w, out_h, out_w) << " at " << i;
  }
}

TEST(F32ResizeBilinearGeneric, MatchesTorchUpscale) {
  expect_matches_torch(2, 3, 5, 6, 10, torch_expected::kResize2x3x5To6x10);
  expect_matches_torch(1, 2, 3, 8, 12, torch_expected::kResize1x2x3To8x12);
}

TEST(F32ResizeBilinearGeneric, MatchesTorchDownscale) {
  expect_matches_torch(1, 9, 4, 8, 4, torch_expected::kResize1x9x4To8x4);
  expect_matches_torch(1, 45, 6, 44, 6, torch_expected::kResize1x45x6To44x6);
  expect_matches_torch(1, 4, 6, 3, 5, torch_expected::kResize1x4x6To3x5);
}

void expect_matches_reference(int c, int in_h, int in_w, int out_h, int out_w) {
  std::mt19937 rng(kSeed);
  GuardedBuffer in(static_cast<size_t>(c) * in_h * in_w);
  fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
  GuardedBuffer out(static_cast<size_t>(c) * out_h * out_w, kOutputGuard);
  f32_resize_bilinear__generic(c, in_h, in_w, in.data(), out_h, out_w, out.data(), 0, out_h);
  ASSERT_TRUE(out.guards_intact()) << shape(c, in_h, in_w, out_h, out_w);
  std::vector<double> ref;
  reference::resize_bilinear(c, in_h, in_w, in.data(), out_h, out_w, ref);
  // Float weights and two float interpolation steps: a few ulps of |x| <= 1.
  for (size_t i = 0; i < ref.size(); ++i) {
    ASSERT_NEAR(out[i], ref[i], 1e-6) << shape(c, in_h, in_w, out_h, out_w) << " at " << i;
  }
}

TEST(F32ResizeBilinearGeneric, XFeatShapes) {
  expect_matches_reference(1, 360, 480, 352, 480);
  expect_matches_reference(64, 22, 30, 44, 60);
  expect_matches_reference(64, 11, 15, 44, 60);
}

TEST(F32ResizeBilinearGeneric, OddSizesAndIdentity) {
  for (int in_size : {1, 2, 3, 7, 13}) {
    for (int out_size : {1, 2, 5, 8, 24, 70}) {
      expect_matches_reference(2, in_size, out_size, out_size, in_size);
      if (HasFatalFailure()) return;
    }
  }
  expect_matches_reference(3, 7, 9, 7, 9);  // same size: a copy
}

}  // namespace
}  // namespace xfeat::kernels
