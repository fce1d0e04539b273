// Elementwise sum (see f32_add__generic, the specification), 16 floats per iteration: the same
// single rounding per element, so bit-exact. out may alias a or b.
#include <arm_neon.h>

#include <cassert>

#include "runtime/kernels/arm/kernels_neon.h"

namespace xfeat::kernels {

void f32_add__neon_x16(size_t n, const float* a, const float* b, float* out) {
  assert(a != nullptr && b != nullptr && out != nullptr);
  size_t i = 0;
  for (; i + 16 <= n; i += 16) {
    const float32x4x4_t x = vld1q_f32_x4(a + i), y = vld1q_f32_x4(b + i);
    const float32x4x4_t sum = {{vaddq_f32(x.val[0], y.val[0]), vaddq_f32(x.val[1], y.val[1]),
                                vaddq_f32(x.val[2], y.val[2]), vaddq_f32(x.val[3], y.val[3])}};
    vst1q_f32_x4(out + i, sum);
  }
  for (; i + 4 <= n; i += 4) vst1q_f32(out + i, vaddq_f32(vld1q_f32(a + i), vld1q_f32(b + i)));
  for (; i < n; ++i) out[i] = a[i] + b[i];
}

}  // namespace xfeat::kernels
