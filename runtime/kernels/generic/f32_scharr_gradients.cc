// Scharr gradients of a plane, normalised to grey levels per pixel: the x and y derivative images
// the Lucas–Kanade templates sample (f32_lk_template), made once per pyramid level instead of once
// per point and level. Linear and shift-invariant, so bilinearly sampling them equals taking the
// gradients of the bilinearly sampled window.
#include <cstddef>

#include "runtime/kernels/generic/kernels.h"

namespace xfeat::kernels {

void f32_scharr_gradients__generic(int h, int w, const float* in, int stride, float* gx, float* gy) {
  for (int y = 0; y < h; ++y) {
    const float* mid = in + static_cast<ptrdiff_t>(y) * stride;
    const float* up = mid - stride;
    const float* down = mid + stride;
    float* ox = gx + static_cast<ptrdiff_t>(y) * stride;
    float* oy = gy + static_cast<ptrdiff_t>(y) * stride;
    for (int x = 0; x < w; ++x) {
      ox[x] = (3 * (up[x + 1] - up[x - 1]) + 10 * (mid[x + 1] - mid[x - 1]) + 3 * (down[x + 1] - down[x - 1])) *
              (1.0f / 32);
      oy[x] = (3 * (down[x - 1] - up[x - 1]) + 10 * (down[x] - up[x]) + 3 * (down[x + 1] - up[x + 1])) *
              (1.0f / 32);
    }
  }
}

}  // namespace xfeat::kernels
