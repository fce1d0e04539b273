// What the fused similarity + argmax tiles are checked with: descriptors with exact ties (repeated
// rows and columns), prior running maxima, and the tile's fold through fold_similarity_maxima as
// the expectation.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "runtime/match/f32_similarity_argmax_tile.h"
#include "tests/match/random_descriptors.h"

namespace xfeat::testing {

// Running maxima with storage; `padding` extra columns, as the NEON tile may touch.
struct MaximaStore {
  std::vector<float> row_best, col_best;
  std::vector<int32_t> row_arg, col_arg;
  MaximaStore(int rows, int cols, int padding, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> prior(-0.2f, 0.6f);  // some bests a tile beats, some it does not
    for (int r = 0; r < rows; ++r) {
      row_best.push_back(r % 3 == 0 ? -INFINITY : prior(rng));
      row_arg.push_back(static_cast<int32_t>(rng() % 1000));
    }
    for (int c = 0; c < cols + padding; ++c) {
      col_best.push_back(c % 3 == 1 || c >= cols ? -INFINITY : prior(rng));
      col_arg.push_back(static_cast<int32_t>(rng() % 1000));
    }
  }
  SimilarityMaxima view() { return {row_best.data(), row_arg.data(), col_best.data(), col_arg.data()}; }
};

// Unit descriptors where every 5th repeats the one 3 before: exact ties along rows and columns.
inline std::vector<float> descriptors_with_ties(int n, unsigned seed) {
  std::vector<float> d = random_unit_descriptors(n, seed);
  for (int i = 3; i < n; i += 5)
    for (int k = 0; k < kDescriptorDim; ++k) d[i * kDescriptorDim + k] = d[(i - 3) * kDescriptorDim + k];
  return d;
}

// `tile` (an argmax tile) against `reference` (the similarity tile whose values it folds), folded
// by fold_similarity_maxima: equal bests and indices, over row and column tails and ties.
template <class ArgmaxTile, class SimilarityTile>
void expect_argmax_tile_folds(ArgmaxTile tile, SimilarityTile reference, int padding) {
  for (int rows : {1, 2, 3, 7, 8, 9, 15, 16, 17, 40}) {
    for (int cols : {1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 32, 33, 63, 64, 65, 130}) {
      const int b_t_stride = cols + padding + 3, row0 = 1000, col0 = 2000;
      const std::vector<float> a = descriptors_with_ties(rows, 100 + rows);
      const std::vector<float> b = descriptors_with_ties(cols, 300 + cols);
      const std::vector<float> b_t = transposed_descriptors(b, cols, b_t_stride, 0.25f);
      std::vector<float> sim(static_cast<size_t>(rows) * cols);
      reference(a.data(), rows, b_t.data(), b_t_stride, cols, sim.data(), cols);
      MaximaStore expected(rows, cols, padding, rows * 100 + cols), got = expected;
      fold_similarity_maxima(sim.data(), cols, rows, cols, row0, col0, expected.view());
      tile(a.data(), rows, row0, b_t.data(), b_t_stride, cols, col0, got.view());
      for (int r = 0; r < rows; ++r) {
        ASSERT_EQ(got.row_best[r], expected.row_best[r]) << rows << "x" << cols << " row " << r;
        ASSERT_EQ(got.row_arg[r], expected.row_arg[r]) << rows << "x" << cols << " row " << r;
      }
      for (int c = 0; c < cols + padding; ++c) {
        ASSERT_EQ(got.col_best[c], expected.col_best[c]) << rows << "x" << cols << " column " << c;
        ASSERT_EQ(got.col_arg[c], expected.col_arg[c]) << rows << "x" << cols << " column " << c;
      }
    }
  }
}

}  // namespace xfeat::testing
