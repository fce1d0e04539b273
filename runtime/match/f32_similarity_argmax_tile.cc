// Generic fused similarity + argmax tile (see f32_similarity_argmax_tile.h): the generic similarity
// tile, one block of kBlockRows x kBlockCols at a time into a stack buffer, then the plain fold.
#include "runtime/match/f32_similarity_argmax_tile.h"

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "xfeat/features.h"
#include "runtime/match/f32_similarity_tile.h"

namespace xfeat {
namespace {

constexpr int kBlockRows = 8;
constexpr int kBlockCols = 64;

}  // namespace

void fold_similarity_maxima(const float* sim, int sim_stride, int rows, int cols, int row0, int col0,
                            const SimilarityMaxima& m) {
  for (int r = 0; r < rows; ++r) {
    const float* __restrict s = sim + static_cast<size_t>(r) * sim_stride;
    float best = m.row_best[r];
    int32_t arg = m.row_arg[r];
    for (int c = 0; c < cols; ++c) {
      if (s[c] > best) {
        best = s[c];
        arg = col0 + c;
      }
    }
    m.row_best[r] = best;
    m.row_arg[r] = arg;
    for (int c = 0; c < cols; ++c) {
      if (s[c] > m.col_best[c]) {
        m.col_best[c] = s[c];
        m.col_arg[c] = row0 + r;
      }
    }
  }
}

void f32_similarity_argmax_tile__generic(const float* a, int rows, int row0, const float* b_t, int b_t_stride,
                                         int cols, int col0, const SimilarityMaxima& m) {
  assert(rows > 0 && cols > 0 && cols <= b_t_stride);
  float sim[kBlockRows * kBlockCols];
  for (int r = 0; r < rows; r += kBlockRows) {
    const int n_rows = std::min(kBlockRows, rows - r);
    for (int c = 0; c < cols; c += kBlockCols) {
      const int n_cols = std::min(kBlockCols, cols - c);
      f32_similarity_tile__generic(a + static_cast<size_t>(r) * kDescriptorDim, n_rows, b_t + c, b_t_stride, n_cols,
                                   sim, kBlockCols);
      const SimilarityMaxima block{m.row_best + r, m.row_arg + r, m.col_best + c, m.col_arg + c};
      fold_similarity_maxima(sim, kBlockCols, n_rows, n_cols, row0 + r, col0 + c, block);
    }
  }
}

}  // namespace xfeat
