// Non-overlapping 4x4 mean (avg_pool2d(kernel 4, stride 4)). The specification for every optimised
// avgpool4x4s4 kernel.
//
// Layout: in is c x h x w, out is c x (h/4) x (w/4); rows and columns past the last full block are
// ignored, as torch does. Each window is summed row by row in float, left to right, then divided
// by 16: the order of ATen's CPU avg_pool2d, so results agree bit for bit.
#include "runtime/kernels/generic/kernels.h"

#include <cassert>

namespace xfeat::kernels {

void f32_avgpool4x4s4__generic(int c, int h, int w, const float* in, float* out) {
  assert(c > 0 && h >= 4 && w >= 4);
  assert(in != nullptr && out != nullptr);
  constexpr int kWindow = 4;
  const int out_h = h / kWindow;
  const int out_w = w / kWindow;
  for (int ch = 0; ch < c; ++ch) {
    const float* plane = in + static_cast<size_t>(ch) * h * w;
    float* out_plane = out + static_cast<size_t>(ch) * out_h * out_w;
    for (int y = 0; y < out_h; ++y) {
      for (int x = 0; x < out_w; ++x) {
        float sum = 0.0f;
        for (int ky = 0; ky < kWindow; ++ky) {
          const float* src = plane + (y * kWindow + ky) * w + x * kWindow;
          for (int kx = 0; kx < kWindow; ++kx) sum += src[kx];
        }
        out_plane[y * out_w + x] = sum / (kWindow * kWindow);
      }
    }
  }
}

}  // namespace xfeat::kernels
