// The generic fused similarity + argmax tile: the generic similarity tile folded in order (ties,
// tails, prior maxima), and the fold itself against a hand-made tile.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "runtime/match/f32_similarity_argmax_tile.h"
#include "runtime/match/f32_similarity_tile.h"
#include "tests/match/argmax_tile_check.h"

namespace xfeat {
namespace {

TEST(FoldSimilarityMaxima, KeepsTheFirstOfEqualMaxima) {
  // 2 x 3: row 0 ties at columns 1 and 2, column 0 ties at rows 0 and 1.
  const float sim[] = {0.5f, 0.9f, 0.9f,  //
                       0.5f, 0.1f, 0.95f};
  float row_best[] = {-INFINITY, 0.92f}, col_best[] = {-INFINITY, -INFINITY, 0.9f};
  int32_t row_arg[] = {0, 7}, col_arg[] = {0, 0, 4};
  fold_similarity_maxima(sim, 3, 2, 3, 10, 20, {row_best, row_arg, col_best, col_arg});
  EXPECT_EQ(row_best[0], 0.9f);
  EXPECT_EQ(row_arg[0], 21);
  EXPECT_EQ(row_best[1], 0.95f);
  EXPECT_EQ(row_arg[1], 22);
  EXPECT_EQ(col_arg[0], 10);
  EXPECT_EQ(col_arg[1], 10);
  EXPECT_EQ(col_best[2], 0.95f);  // 0.9 at row 0 does not beat the prior 0.9
  EXPECT_EQ(col_arg[2], 11);
}

TEST(F32SimilarityArgmaxTile, FoldsTheGenericTile) {
  testing::expect_argmax_tile_folds(f32_similarity_argmax_tile__generic, f32_similarity_tile__generic, 0);
}

}  // namespace
}  // namespace xfeat
