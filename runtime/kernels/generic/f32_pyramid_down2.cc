// One image pyramid step: 5x5 binomial smoothing, every second pixel (OpenCV's pyrDown). The
// specification for any optimised pyramid kernel.
#include <cassert>
#include <cstddef>

#include "runtime/kernels/generic/kernels.h"

namespace xfeat::kernels {

void f32_pyramid_down2__generic(int in_h, int in_w, const float* in, int in_stride, float* out, int out_stride) {
  assert(in_h > 0 && in_w > 0 && in != nullptr && out != nullptr);
  const int out_h = (in_h + 1) / 2, out_w = (in_w + 1) / 2;
  assert(in_stride >= in_w + 4 && out_stride >= out_w);
  constexpr float kTap[5] = {1.0f / 16, 4.0f / 16, 6.0f / 16, 4.0f / 16, 1.0f / 16};
  for (int y = 0; y < out_h; ++y) {
    const float* rows[5];
    for (int k = 0; k < 5; ++k) rows[k] = in + static_cast<ptrdiff_t>(2 * y + k - 2) * in_stride;
    float* dst = out + static_cast<ptrdiff_t>(y) * out_stride;
    for (int x = 0; x < out_w; ++x) {
      float sum = 0.0f;
      for (int k = 0; k < 5; ++k) {
        const float* r = rows[k] + 2 * x - 2;
        sum += kTap[k] * (kTap[0] * r[0] + kTap[1] * r[1] + kTap[2] * r[2] + kTap[3] * r[3] + kTap[4] * r[4]);
      }
      dst[x] = sum;
    }
  }
}

}  // namespace xfeat::kernels
