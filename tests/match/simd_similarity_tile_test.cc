// The SIMD similarity tile of this build against the generic tile: f32_similarity_tile__neon_4x16
// on aarch64, f32_similarity_tile__avx512f_8x32 on x86-64 builds with XFEAT_ISA=avx512 (the
// definitions come from tests/match/CMakeLists.txt). Every row tail (rows % 4 and % 8), column
// tails (cols % 16, % 32 and % 4), strides wider than the tile; cells outside the tile must stay
// untouched. Tolerance: 4 * FLT_EPSILON * sqrt(64) * sum |a_k * b_k| (the SIMD kernels fuse the
// multiply-adds).
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <vector>

#include "runtime/match/f32_similarity_tile.h"
#if XFEAT_TEST_SIMILARITY_NEON
#include "runtime/match/arm/f32_similarity_tile_neon.h"
#else
#include "runtime/kernels/isa_support.h"
#include "runtime/match/x86/f32_similarity_tile_avx512.h"
#endif
#include "tests/match/random_descriptors.h"

namespace xfeat {
namespace {

constexpr float kGuard = 12345.0f;

#if XFEAT_TEST_SIMILARITY_NEON
constexpr auto kSimdTile = f32_similarity_tile__neon_4x16;
#else
constexpr auto kSimdTile = f32_similarity_tile__avx512f_8x32;
#endif

TEST(F32SimilarityTileSimd, MatchesGeneric) {
#if !XFEAT_TEST_SIMILARITY_NEON
  ASSERT_TRUE(kernels::cpu_runs_isa("avx512")) << "an avx512 build on a CPU without AVX-512F";
#endif
  for (int rows : {1, 2, 3, 4, 5, 7, 8, 9, 15, 17, 64}) {
    for (int cols : {1, 2, 3, 4, 5, 15, 16, 17, 19, 31, 32, 33, 47, 63, 64, 65}) {
      const int b_t_stride = cols + 5, sim_stride = cols + 3;
      const std::vector<float> a = testing::random_unit_descriptors(rows, 1000 + rows);
      const std::vector<float> b = testing::random_unit_descriptors(cols, 2000 + cols);
      const std::vector<float> b_t = testing::transposed_descriptors(b, cols, b_t_stride, kGuard);
      std::vector<float> expected(static_cast<size_t>(rows) * sim_stride, kGuard);
      std::vector<float> got(expected.size(), kGuard);

      f32_similarity_tile__generic(a.data(), rows, b_t.data(), b_t_stride, cols, expected.data(), sim_stride);
      kSimdTile(a.data(), rows, b_t.data(), b_t_stride, cols, got.data(), sim_stride);

      for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < sim_stride; ++c) {
          const size_t i = static_cast<size_t>(r) * sim_stride + c;
          if (c >= cols) {
            ASSERT_EQ(got[i], kGuard) << "wrote outside the tile at " << r << "," << c << " (" << rows << "x" << cols
                                      << ")";
            continue;
          }
          double magnitude = 0.0;
          for (int k = 0; k < kDescriptorDim; ++k)
            magnitude += std::fabs(double(a[r * kDescriptorDim + k]) * b[c * kDescriptorDim + k]);
          ASSERT_NEAR(got[i], expected[i], 4.0 * FLT_EPSILON * std::sqrt(double(kDescriptorDim)) * magnitude)
              << "rows " << rows << " cols " << cols << " strides " << b_t_stride << "/" << sim_stride << " at " << r
              << "," << c;
        }
      }
    }
  }
}

}  // namespace
}  // namespace xfeat
