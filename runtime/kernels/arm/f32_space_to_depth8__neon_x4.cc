// Space-to-depth by 8x8 cells (see f32_space_to_depth8__generic, the specification), 4 cells of an
// input row per iteration: two de-interleaving loads and even/odd unzips give each of the cells'
// 8 columns as one vector of 4 output pixels. A copy, so bit-exact.
#include <arm_neon.h>

#include <cassert>

#include "runtime/kernels/arm/kernels_neon.h"

namespace xfeat::kernels {

void f32_space_to_depth8__neon_x4(int h, int w, const float* in, float* out, int row_begin, int row_end) {
  constexpr int kCell = 8;
  assert(h > 0 && w > 0 && h % kCell == 0 && w % kCell == 0);
  assert(in != nullptr && out != nullptr);
  const int cells_h = h / kCell;
  const int cells_w = w / kCell;
  assert(0 <= row_begin && row_begin <= row_end && row_end <= cells_h);
  const size_t out_plane = static_cast<size_t>(cells_h) * cells_w;
  for (int y = row_begin; y < row_end; ++y) {
    for (int ky = 0; ky < kCell; ++ky) {
      const float* src = in + static_cast<size_t>(y * kCell + ky) * w;
      float* dst = out + ky * kCell * out_plane + static_cast<size_t>(y) * cells_w;
      int x = 0;
      for (; x + 4 <= cells_w; x += 4) {
        // Lane k of cells01.val[c] is column c or c + 4 of cell 0 or 1: {0[c], 0[c+4], 1[c], 1[c+4]}.
        const float32x4x4_t cells01 = vld4q_f32(src + x * kCell);
        const float32x4x4_t cells23 = vld4q_f32(src + x * kCell + 2 * kCell);
        for (int c = 0; c < 4; ++c) {
          vst1q_f32(dst + c * out_plane + x, vuzp1q_f32(cells01.val[c], cells23.val[c]));
          vst1q_f32(dst + (c + 4) * out_plane + x, vuzp2q_f32(cells01.val[c], cells23.val[c]));
        }
      }
      for (; x < cells_w; ++x)
        for (int kx = 0; kx < kCell; ++kx) dst[kx * out_plane + x] = src[x * kCell + kx];
    }
  }
}

}  // namespace xfeat::kernels
