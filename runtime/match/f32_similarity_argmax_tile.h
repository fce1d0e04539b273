// The matcher's fused inner loop: dot products of a tile of descriptor rows against a tile of
// descriptor columns (as f32_similarity_tile), folded straight into running row and column maxima
// and their first indices, so no similarity is stored. This generic version is the specification
// for the NEON and AVX-512 variants, which are tested against it.
#pragma once

#include <cstdint>

namespace xfeat {

// Running maxima of a similarity matrix: row_best[r] = max over the columns seen so far of
// sim[r][c], row_arg[r] the first such column; col_best/col_arg the same over rows. Each pointer
// points at the tile's first row (row_*) or column (col_*).
struct SimilarityMaxima {
  float* row_best;
  int32_t* row_arg;
  float* col_best;
  int32_t* col_arg;
};

// Folds a block of similarities sim[r * sim_stride + c] (r < rows, c < cols), whose first row and
// column are matrix row row0 and column col0, into m: visiting each row's columns and each column's
// rows in ascending order, a strictly greater similarity replaces the best and its index (so the
// first maximum wins, as torch.argmax).
void fold_similarity_maxima(const float* sim, int sim_stride, int rows, int cols, int row0, int col0,
                            const SimilarityMaxima& m);

// fold_similarity_maxima of the tile f32_similarity_tile__generic computes (same layout and
// contract: a is rows x 64, b_t 64 rows of cols floats b_t_stride apart), without storing it.
// row0, col0: the matrix row and column of the tile's first row and column.
void f32_similarity_argmax_tile__generic(const float* a, int rows, int row0, const float* b_t, int b_t_stride,
                                         int cols, int col0, const SimilarityMaxima& m);

}  // namespace xfeat
