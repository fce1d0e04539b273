// Instance norm's normalisation (see f32_instance_norm_apply__generic, the specification), 16
// pixels per iteration (eight independent chains of double operations, to cover their latency):
// the same double subtraction and multiplication, rounded once, so bit-exact.
#include <arm_neon.h>

#include <cassert>

#include "runtime/kernels/arm/kernels_neon.h"

namespace xfeat::kernels {

void f32_instance_norm_apply__neon_x16(const float* in, double mean, double inv_std, float* out, int pixel_begin,
                                       int pixel_end) {
  assert(in != nullptr && out != nullptr && pixel_begin <= pixel_end);
  const float64x2_t mean2 = vdupq_n_f64(mean), inv_std2 = vdupq_n_f64(inv_std);
  auto normalise = [&](float32x4_t x) {
    const float64x2_t lo = vmulq_f64(vsubq_f64(vcvt_f64_f32(vget_low_f32(x)), mean2), inv_std2);
    const float64x2_t hi = vmulq_f64(vsubq_f64(vcvt_high_f64_f32(x), mean2), inv_std2);
    return vcvt_high_f32_f64(vcvt_f32_f64(lo), hi);
  };
  int p = pixel_begin;
  for (; p + 16 <= pixel_end; p += 16) {
    // All loads before the stores: out may alias in. Separate q loads, not vld1q_f32_x4, whose
    // consecutive-register operands cost GCC a move per vector.
    const float32x4_t x0 = vld1q_f32(in + p), x1 = vld1q_f32(in + p + 4);
    const float32x4_t x2 = vld1q_f32(in + p + 8), x3 = vld1q_f32(in + p + 12);
    vst1q_f32(out + p, normalise(x0));
    vst1q_f32(out + p + 4, normalise(x1));
    vst1q_f32(out + p + 8, normalise(x2));
    vst1q_f32(out + p + 12, normalise(x3));
  }
  for (; p < pixel_end; ++p) out[p] = static_cast<float>((in[p] - mean) * inv_std);
}

}  // namespace xfeat::kernels
