// f32_resize_bilinear__avx512f_x16 against the generic kernel (x86-64 with AVX-512F only): bit for
// bit (kernels_avx512.h), on odd shapes (every column tail, chunk boundaries, up- and downscales,
// both gathers), random shapes and XFeat's resizes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "runtime/kernels/generic/kernels.h"
#include "runtime/kernels/isa_support.h"
#include "runtime/kernels/x86/kernels_avx512.h"
#include "tests/kernels/kernel_test_data.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

void compare(int c, int in_h, int in_w, int out_h, int out_w, uint32_t seed) {
  char what[128];
  std::snprintf(what, sizeof what, "c=%d %dx%d -> %dx%d seed %u", c, in_h, in_w, out_h, out_w, seed);
  std::mt19937 rng(seed);
  GuardedBuffer in(static_cast<size_t>(c) * in_h * in_w);  // NaN guards: a read past the tensor shows
  fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
  const size_t n = static_cast<size_t>(c) * out_h * out_w;
  GuardedBuffer expected(n, kOutputGuard), got(n, kOutputGuard);
  f32_resize_bilinear__generic(c, in_h, in_w, in.data(), out_h, out_w, expected.data(), 0, out_h);
  // In two row ranges (the threads' split), cut off the middle: the same bits.
  const int cut = out_h / 3;
  f32_resize_bilinear__avx512f_x16(c, in_h, in_w, in.data(), out_h, out_w, got.data(), 0, cut);
  f32_resize_bilinear__avx512f_x16(c, in_h, in_w, in.data(), out_h, out_w, got.data(), cut, out_h);
  ASSERT_TRUE(got.guards_intact()) << what;
  for (size_t i = 0; i < n; ++i) {
    const size_t x = i % out_w, y = i / out_w % out_h, ch = i / (static_cast<size_t>(out_w) * out_h);
    ASSERT_TRUE(same_bits(got[i], expected[i])) << what << " at channel " << ch << " row " << y << " column " << x
                                                << ": avx512 " << got[i] << " generic " << expected[i];
  }
}

TEST(F32ResizeBilinearAvx512, OddSizes) {
  if (!cpu_runs_isa("avx512")) GTEST_SKIP() << "no AVX-512F";
  uint32_t seed = kSeed;
  // Downscales past a ratio of 2 (9 -> 3, 13 -> 4) take the gathers.
  for (int in_size : {1, 2, 3, 5, 8, 9, 13, 40})
    for (int out_size : {1, 2, 3, 4, 5, 7, 9, 15, 16, 17, 26, 33}) {
      compare(2, in_size, in_size + 4, out_size, out_size + 1, seed++);
      compare(1, out_size, in_size, in_size + 1, out_size + 2, seed++);
      if (HasFatalFailure()) return;
    }
}

TEST(F32ResizeBilinearAvx512, ChunkBoundaries) {
  if (!cpu_runs_isa("avx512")) GTEST_SKIP() << "no AVX-512F";
  uint32_t seed = kSeed;
  for (int out_w : {255, 256, 257, 271, 512, 530}) {
    compare(1, 37, 101, 19, out_w, seed++);
    compare(1, 31, 603, 40, out_w, seed++);
    if (HasFatalFailure()) return;
  }
}

TEST(F32ResizeBilinearAvx512, RandomShapes) {
  if (!cpu_runs_isa("avx512")) GTEST_SKIP() << "no AVX-512F";
  std::mt19937 rng(kSeed);
  std::uniform_int_distribution<int> size(1, 90), channels(1, 5);
  for (int trial = 0; trial < 200; ++trial) {
    const int c = channels(rng), in_h = size(rng), in_w = size(rng), out_h = size(rng), out_w = size(rng);
    compare(c, in_h, in_w, out_h, out_w, kSeed + trial);
    if (HasFatalFailure()) return;
  }
}

TEST(F32ResizeBilinearAvx512, XFeatShapes) {
  if (!cpu_runs_isa("avx512")) GTEST_SKIP() << "no AVX-512F";
  compare(1, 360, 480, 352, 480, kSeed);  // the frame to the network's multiple of 32
  compare(64, 22, 30, 44, 60, kSeed);     // block4 up to block3's 1/8 resolution
  compare(64, 11, 15, 44, 60, kSeed);     // block5
}

}  // namespace
}  // namespace xfeat::kernels
