// AVX-512F variant of the matcher's similarity tile (x86-64 builds with XFEAT_ISA=avx512 only; the
// generic one in runtime/match/f32_similarity_tile.h is the specification it is tested against).
#pragma once

namespace xfeat {

// Same contract as f32_similarity_tile__generic; 8 rows x 32 columns per register tile.
void f32_similarity_tile__avx512f_8x32(const float* a, int rows, const float* b_t, int b_t_stride, int cols,
                                       float* sim, int sim_stride);

}  // namespace xfeat
