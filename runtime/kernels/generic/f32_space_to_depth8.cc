// Unfold each 8x8 cell of one plane into 64 channels: out[ky*8+kx][y][x] = in[y*8+ky][x*8+kx], as
// x.unfold(2,8,8).unfold(3,8,8).reshape(B,C,H/8,W/8,64).permute(0,1,4,2,3) with C = 1. The
// specification for every optimised space_to_depth8 kernel.
#include "runtime/kernels/generic/kernels.h"

#include <cassert>

namespace xfeat::kernels {

void f32_space_to_depth8__generic(int h, int w, const float* in, float* out, int row_begin, int row_end) {
  constexpr int kCell = 8;
  assert(h > 0 && w > 0 && h % kCell == 0 && w % kCell == 0);
  assert(in != nullptr && out != nullptr);
  const int cells_h = h / kCell;
  const int cells_w = w / kCell;
  assert(0 <= row_begin && row_begin <= row_end && row_end <= cells_h);
  const size_t out_plane = static_cast<size_t>(cells_h) * cells_w;
  for (int ky = 0; ky < kCell; ++ky) {
    for (int kx = 0; kx < kCell; ++kx) {
      float* dst = out + (ky * kCell + kx) * out_plane;
      for (int y = row_begin; y < row_end; ++y) {
        const float* src = in + static_cast<size_t>(y * kCell + ky) * w + kx;
        for (int x = 0; x < cells_w; ++x) dst[y * cells_w + x] = src[x * kCell];
      }
    }
  }
}

}  // namespace xfeat::kernels
