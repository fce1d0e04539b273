// NEON Lucas–Kanade iterations: the generic kernel's loop (lk_iterate, lk_refine.h) with the
// window sums four pixels at a time (unaligned loads of the two rows and their right neighbours,
// five running vector sums), the row tail scalar. Sums in another order than the generic kernel:
// tested against it within a tolerance (tests/kernels/neon_lk_iterate_test.cc).
#include <arm_neon.h>

#include <cassert>
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"

namespace xfeat::kernels {

void f32_lk_iterate__neon_x4(const LkPlane& cur, const LkTemplate& t, const float* scratch, float guess_x,
                             float guess_y, const LkParams& params, LkResult* result) {
  assert(scratch != nullptr && result != nullptr && t.half_window >= 1);
  assert(cur.pad >= lk_required_pad(t.half_window));
  const LkWindow win = lk_window(t, scratch);
  const int n = win.n, stride = cur.stride;
  const float *values = win.values, *gx = win.gx, *gy = win.gy;
  const float mean = t.mean;
  lk_iterate(cur, t, guess_x, guess_y, params, [&](const LkSampling& at) {
    const float32x4_t w00 = vdupq_n_f32(at.w00), w01 = vdupq_n_f32(at.w01);
    const float32x4_t w10 = vdupq_n_f32(at.w10), w11 = vdupq_n_f32(at.w11);
    const float32x4_t vmean = vdupq_n_f32(mean);
    float32x4_t sj = vdupq_n_f32(0), sjj = sj, sij = sj, sgx = sj, sgy = sj;
    LkWindowSums tail;
    for (int j = 0; j < n; ++j) {
      const float* r0 = at.top_left + static_cast<ptrdiff_t>(j) * stride;
      const float* r1 = r0 + stride;
      const int k0 = j * n;
      int i = 0;
      for (; i + 4 <= n; i += 4) {
        float32x4_t v = vmulq_f32(w00, vld1q_f32(r0 + i));
        v = vfmaq_f32(v, w01, vld1q_f32(r0 + i + 1));
        v = vfmaq_f32(v, w10, vld1q_f32(r1 + i));
        v = vfmaq_f32(v, w11, vld1q_f32(r1 + i + 1));
        v = vsubq_f32(v, vmean);
        sj = vaddq_f32(sj, v);
        sjj = vfmaq_f32(sjj, v, v);
        sij = vfmaq_f32(sij, vld1q_f32(values + k0 + i), v);
        sgx = vfmaq_f32(sgx, vld1q_f32(gx + k0 + i), v);
        sgy = vfmaq_f32(sgy, vld1q_f32(gy + k0 + i), v);
      }
      for (; i < n; ++i) {
        const float v = at.w00 * r0[i] + at.w01 * r0[i + 1] + at.w10 * r1[i] + at.w11 * r1[i + 1] - mean;
        tail.j += v, tail.jj += v * v, tail.ij += values[k0 + i] * v, tail.gxj += gx[k0 + i] * v;
        tail.gyj += gy[k0 + i] * v;
      }
    }
    LkWindowSums s;
    s.j = vaddvq_f32(sj) + tail.j, s.jj = vaddvq_f32(sjj) + tail.jj, s.ij = vaddvq_f32(sij) + tail.ij;
    s.gxj = vaddvq_f32(sgx) + tail.gxj, s.gyj = vaddvq_f32(sgy) + tail.gyj;
    return s;
  }, result);
}

}  // namespace xfeat::kernels
