// Dot products of a tile of descriptor rows against a tile of descriptor columns: the inner loop
// of the matcher's blocked similarity matrix. This generic version is the specification for any
// optimised (NEON) variant, which is tested against it.
#pragma once

namespace xfeat {

// sim[r * sim_stride + c] = sum_k a[r * 64 + k] * b_t[k * b_t_stride + c], r < rows, c < cols.
//
// Layout: `a` holds `rows` descriptors of 64 floats, row-major. `b_t` holds `cols` descriptors
// transposed (64 rows of `cols` floats, `b_t_stride` apart), so the innermost loop runs along
// contiguous columns and vectorises. Products are summed in ascending k. sim must not overlap the
// inputs. rows, cols > 0; cols <= b_t_stride and cols <= sim_stride.
void f32_similarity_tile__generic(const float* a, int rows, const float* b_t, int b_t_stride, int cols,
                                  float* sim, int sim_stride);

}  // namespace xfeat
