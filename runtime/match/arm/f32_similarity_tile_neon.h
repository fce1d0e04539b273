// NEON variant of the matcher's similarity tile (aarch64 builds only; the generic one in
// runtime/match/f32_similarity_tile.h is the specification it is tested against).
#pragma once

namespace xfeat {

// Same contract as f32_similarity_tile__generic; 4 rows x 16 columns per register tile.
void f32_similarity_tile__neon_4x16(const float* a, int rows, const float* b_t, int b_t_stride, int cols, float* sim,
                                    int sim_stride);

}  // namespace xfeat
