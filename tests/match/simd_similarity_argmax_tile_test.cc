// The SIMD fused similarity + argmax tile of this build against the fold of its own SIMD similarity
// tile (the same similarities, bit for bit): f32_similarity_argmax_tile__neon_8x8 on aarch64
// (with its column padding), f32_similarity_argmax_tile__avx512f_8x32 on x86-64 builds with
// XFEAT_ISA=avx512. Exact: equal maxima and first indices over row and column tails and ties.
#include <gtest/gtest.h>

#if XFEAT_TEST_SIMILARITY_NEON
#include "runtime/match/arm/f32_similarity_tile_neon.h"
#else
#include "runtime/kernels/isa_support.h"
#include "runtime/match/x86/f32_similarity_tile_avx512.h"
#endif
#include "tests/match/argmax_tile_check.h"

namespace xfeat {
namespace {

TEST(F32SimilarityArgmaxTileSimd, FoldsTheSimdTile) {
#if XFEAT_TEST_SIMILARITY_NEON
  testing::expect_argmax_tile_folds(f32_similarity_argmax_tile__neon_8x8, f32_similarity_tile__neon_4x16, 7);
#else
  ASSERT_TRUE(kernels::cpu_runs_isa("avx512")) << "an avx512 build on a CPU without AVX-512F";
  testing::expect_argmax_tile_folds(f32_similarity_argmax_tile__avx512f_8x32, f32_similarity_tile__avx512f_8x32, 0);
#endif
}

}  // namespace
}  // namespace xfeat
