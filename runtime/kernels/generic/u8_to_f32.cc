// 8-bit grey to fp32, out = float(in) / divisor. The specification for every optimised u8_to_f32
// kernel.
//
// A true division, not a multiplication by 1/divisor: the reference's `.float() / 255.0` divides,
// and x * (1/255.f) differs from it for 126 of the 256 byte values.
#include "runtime/kernels/generic/kernels.h"

#include <cassert>

namespace xfeat::kernels {

void u8_to_f32__generic(int h, int w, const uint8_t* in, int stride_bytes, float divisor, float* out) {
  assert(h > 0 && w > 0 && stride_bytes >= w);
  assert(in != nullptr && out != nullptr);
  assert(divisor != 0.0f);
  for (int y = 0; y < h; ++y) {
    const uint8_t* src = in + static_cast<size_t>(y) * stride_bytes;
    float* dst = out + static_cast<size_t>(y) * w;
    for (int x = 0; x < w; ++x) dst[x] = static_cast<float>(src[x]) / divisor;
  }
}

}  // namespace xfeat::kernels
