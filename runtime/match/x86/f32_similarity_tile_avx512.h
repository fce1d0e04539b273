// AVX-512F variants of the matcher's tiles (x86-64 builds with XFEAT_ISA=avx512 only; the generic
// ones in runtime/match/f32_similarity_tile.h and f32_similarity_argmax_tile.h are the
// specifications they are tested against).
#pragma once

#include "runtime/match/f32_similarity_argmax_tile.h"

namespace xfeat {

// Same contract as f32_similarity_tile__generic; 8 rows x 32 columns per register tile.
void f32_similarity_tile__avx512f_8x32(const float* a, int rows, const float* b_t, int b_t_stride, int cols,
                                       float* sim, int sim_stride);

// Same contract as f32_similarity_argmax_tile__generic, on the similarities of
// f32_similarity_tile__avx512f_8x32 (bit for bit); reads and writes nothing past cols. 8 rows x 32
// columns per register tile.
void f32_similarity_argmax_tile__avx512f_8x32(const float* a, int rows, int row0, const float* b_t, int b_t_stride,
                                              int cols, int col0, const SimilarityMaxima& m);

}  // namespace xfeat
