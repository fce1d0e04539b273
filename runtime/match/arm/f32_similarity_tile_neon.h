// NEON variants of the matcher's tiles (aarch64 builds only; the generic ones in
// runtime/match/f32_similarity_tile.h and f32_similarity_argmax_tile.h are the specifications they
// are tested against).
#pragma once

#include "runtime/match/f32_similarity_argmax_tile.h"

namespace xfeat {

// Same contract as f32_similarity_tile__generic; 4 rows x 16 columns per register tile.
void f32_similarity_tile__neon_4x16(const float* a, int rows, const float* b_t, int b_t_stride, int cols, float* sim,
                                    int sim_stride);

// Same contract as f32_similarity_argmax_tile__generic, on the similarities of
// f32_similarity_tile__neon_4x16 (bit for bit), with padding: b_t has cols rounded up to a
// multiple of 8 readable columns (finite values; read, never used), and m.col_best / m.col_arg as
// many entries (those past cols are read and written back unchanged). 8 rows x 8 columns per
// register tile.
void f32_similarity_argmax_tile__neon_8x8(const float* a, int rows, int row0, const float* b_t, int b_t_stride,
                                          int cols, int col0, const SimilarityMaxima& m);

}  // namespace xfeat
