// The tile kernel against plain double dot products, on every row-block tail and odd column
// counts, with strides wider than the tile; cells outside the tile must stay untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "runtime/match/f32_similarity_tile.h"
#include "tests/match/random_descriptors.h"

namespace xfeat {
namespace {

constexpr float kGuard = 12345.0f;

TEST(F32SimilarityTile, MatchesDoubleDotProducts) {
  for (int rows : {1, 2, 3, 4, 5, 7, 8, 9, 64}) {
    for (int cols : {1, 3, 16, 17, 63, 64}) {
      const int b_t_stride = cols + 5, sim_stride = cols + 3;
      const std::vector<float> a = testing::random_unit_descriptors(rows, 1000 + rows);
      const std::vector<float> b = testing::random_unit_descriptors(cols, 2000 + cols);
      const std::vector<float> b_t = testing::transposed_descriptors(b, cols, b_t_stride, kGuard);
      std::vector<float> sim(static_cast<size_t>(rows) * sim_stride, kGuard);

      f32_similarity_tile__generic(a.data(), rows, b_t.data(), b_t_stride, cols, sim.data(), sim_stride);

      for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < sim_stride; ++c) {
          const float got = sim[r * sim_stride + c];
          if (c >= cols) {
            ASSERT_EQ(got, kGuard) << "wrote outside the tile at " << r << "," << c << " (" << rows << "x" << cols << ")";
            continue;
          }
          double expected = 0.0;
          for (int k = 0; k < kDescriptorDim; ++k) expected += double(a[r * kDescriptorDim + k]) * b[c * kDescriptorDim + k];
          // 64 products of unit vectors' entries: float rounding stays far below 1e-6.
          ASSERT_NEAR(got, expected, 1e-6) << "rows " << rows << " cols " << cols << " at " << r << "," << c;
        }
      }
    }
  }
}

}  // namespace
}  // namespace xfeat
