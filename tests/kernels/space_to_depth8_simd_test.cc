// This target's SIMD space_to_depth8 against the generic kernel: f32_space_to_depth8__neon_x4 on
// aarch64, f32_space_to_depth8__avx512f_x16 on x86-64 (skipped without AVX-512F): bit for bit (a
// copy), on every tail of their 4- and 16-cell loops, on row ranges and on XFeat's frame.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <utility>

#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/simd_op_kernels.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

constexpr auto kSimd = SimdOpKernels::space_to_depth8;

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

TEST(F32SpaceToDepth8Simd, BitExactOnShapesAndRowRanges) {
  if (!SimdOpKernels::available()) GTEST_SKIP() << "no AVX-512F";
  std::mt19937 rng(kSeed);
  // Cell columns: under one step, tails 1 to 3 of 4 and 1 to 15 of 16, several steps, XFeat's 480x352
  // frame (60 cells; 44 as 352x480 transposed).
  const std::pair<int, int> shapes[] = {{8, 8},   {16, 24},  {8, 32},   {24, 40},  {16, 56},  {8, 120}, {24, 128},
                                        {16, 136}, {8, 248}, {16, 256}, {8, 264}, {24, 376}, {352, 480}, {480, 352}};
  for (auto [h, w] : shapes) {
    const int cells_h = h / 8, cells_w = w / 8;
    GuardedBuffer in(static_cast<size_t>(h) * w);
    fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
    const std::pair<int, int> row_ranges[] = {{0, cells_h}, {0, cells_h / 2}, {cells_h / 2, cells_h}};
    for (auto [begin, end] : row_ranges) {
      const size_t n = static_cast<size_t>(64) * cells_h * cells_w;
      GuardedBuffer expected(n, kOutputGuard), got(n, kOutputGuard);
      f32_space_to_depth8__generic(h, w, in.data(), expected.data(), begin, end);
      kSimd(h, w, in.data(), got.data(), begin, end);
      ASSERT_TRUE(got.guards_intact()) << h << "x" << w;
      for (size_t i = 0; i < n; ++i)
        ASSERT_TRUE(same_bits(got[i], expected[i])) << h << "x" << w << " rows " << begin << ".." << end << " at " << i;
    }
  }
}

}  // namespace
}  // namespace xfeat::kernels
