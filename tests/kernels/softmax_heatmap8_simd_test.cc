// This target's SIMD softmax heatmap against the generic kernel: f32_softmax_heatmap8__neon_rr2_p5_x4
// on aarch64, f32_softmax_heatmap8__avx512f_rr2_p5_scalef_x16 on x86-64 (skipped without
// AVX-512F). Every cell tail of either (w % 4, w % 16), logits far apart (exp underflow, the max
// subtraction) and the XFeat 44x60 cell grid, in two row ranges. Tolerance (kernels_neon.h,
// kernels_avx512.h): 1e-6 relative, plus FLT_MIN where results are subnormal or flushed to 0.
#include <gtest/gtest.h>

#include <cfloat>
#include <random>
#include <vector>

#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/simd_op_kernels.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

constexpr auto kSimd = SimdOpKernels::softmax_heatmap8;

constexpr int kLogits = 65;

void compare(int h, int w, float range, uint32_t seed) {
  std::mt19937 rng(seed);
  GuardedBuffer logits(static_cast<size_t>(kLogits) * h * w);
  fill_uniform(logits.data(), logits.size(), -range, range, rng);
  GuardedBuffer expected(static_cast<size_t>(64) * h * w, kOutputGuard);
  GuardedBuffer got(static_cast<size_t>(64) * h * w, kOutputGuard);
  f32_softmax_heatmap8__generic(h, w, logits.data(), expected.data(), 0, h);
  // In two row ranges (the graph's row split), the first possibly empty.
  kSimd(h, w, logits.data(), got.data(), 0, h / 2);
  kSimd(h, w, logits.data(), got.data(), h / 2, h);
  ASSERT_TRUE(got.guards_intact()) << "h=" << h << " w=" << w << " range=" << range << " seed=" << seed;
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_NEAR(got[i], expected[i], 1e-6 * expected[i] + FLT_MIN)
        << "h=" << h << " w=" << w << " range=" << range << " seed=" << seed << " heat pixel " << i << " (row "
        << i / (8 * w) << ", col " << i % (8 * w) << ")";
  }
}

TEST(F32SoftmaxHeatmap8Simd, AllCellTails) {
  if (!SimdOpKernels::available()) GTEST_SKIP() << "no AVX-512F";
  for (int h : {1, 2, 3, 7}) {
    for (int w : {1, 2, 3, 4, 5, 6, 7, 8, 13, 15, 16, 17, 31, 32, 33, 60}) {
      for (float range : {1.0f, 10.0f, 100.0f}) {
        compare(h, w, range, kSeed);
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
  }
}

TEST(F32SoftmaxHeatmap8Simd, XFeatCellGrid) {
  if (!SimdOpKernels::available()) GTEST_SKIP() << "no AVX-512F";
  compare(44, 60, 8.0f, kSeed);
  compare(44, 60, 100.0f, kSeed + 1);
}

}  // namespace
}  // namespace xfeat::kernels
