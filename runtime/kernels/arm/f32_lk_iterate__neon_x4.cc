// NEON Lucas–Kanade iterations: the generic kernel's loop (lk_iterate, lk_refine.h) with the
// window sums four pixels at a time over whole rows of vectors (lk_window_row; a lane mask keeps
// the pixels past the window out of every sum). Two vectors a step
// into two sets of running sums, and each bilinear sample as two independent halves: the A53
// issues in order, and one chain of dependent FMAs per step would stall it on every result.
// Sums in another order than the generic kernel: tested against it within a tolerance
// (tests/kernels/neon_lk_test.cc).
#include <arm_neon.h>

#include <cassert>
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"

namespace xfeat::kernels {
namespace {

struct Sums {
  float32x4_t j, jj, ij, gx, gy;
};

inline void accumulate(Sums& s, float32x4_t v, const float* values, const float* gx, const float* gy) {
  s.j = vaddq_f32(s.j, v);
  s.jj = vfmaq_f32(s.jj, v, v);
  s.ij = vfmaq_f32(s.ij, vld1q_f32(values), v);
  s.gx = vfmaq_f32(s.gx, vld1q_f32(gx), v);
  s.gy = vfmaq_f32(s.gy, vld1q_f32(gy), v);
}

}  // namespace

void f32_lk_iterate__neon_x4(const LkPlane& cur, const LkTemplate& t, float guess_x, float guess_y,
                             const LkParams& params, LkResult* result) {
  assert(result != nullptr && t.half_window >= 1);
  assert(cur.pad >= lk_required_pad(t.half_window));
  const int n = lk_window_side(t.half_window), row = lk_window_row(t.half_window), stride = cur.stride;
  // Lanes of the last vector of a row that lie inside the window (its padded columns read up to
  // three pixels past it: lk_required_pad counts them).
  const float lane_index[4] = {0, 1, 2, 3};
  const uint32x4_t last_mask = vcltq_f32(vld1q_f32(lane_index), vdupq_n_f32(static_cast<float>(n - (row - 4))));
  const float32x4_t neg_mean = vdupq_n_f32(-t.mean);
  lk_iterate(cur, t, guess_x, guess_y, params, [&](const LkBilinear& at) {
    const float* top_left = cur.data + at.top_left;
    const float32x4_t w00 = vdupq_n_f32(at.w00), w01 = vdupq_n_f32(at.w01);
    const float32x4_t w10 = vdupq_n_f32(at.w10), w11 = vdupq_n_f32(at.w11);
    // J - mean at columns i..i+3 of rows r0, r1 = r0 + stride.
    const auto sample = [&](const float* r0, const float* r1, int i) {
      const float32x4_t upper = vfmaq_f32(vfmaq_f32(neg_mean, w00, vld1q_f32(r0 + i)), w01, vld1q_f32(r0 + i + 1));
      const float32x4_t lower = vfmaq_f32(vmulq_f32(w10, vld1q_f32(r1 + i)), w11, vld1q_f32(r1 + i + 1));
      return vaddq_f32(upper, lower);
    };
    const auto masked = [&](float32x4_t v) {
      return vreinterpretq_f32_u32(vandq_u32(vreinterpretq_u32_f32(v), last_mask));
    };
    const float32x4_t zero = vdupq_n_f32(0);
    Sums a{zero, zero, zero, zero, zero}, b = a;
    for (int j = 0; j < n; ++j) {
      const float* r0 = top_left + static_cast<ptrdiff_t>(j) * stride;
      const float* r1 = r0 + stride;
      const ptrdiff_t k = static_cast<ptrdiff_t>(j) * t.stride;
      const float *vp = t.values + k, *gxp = t.gx + k, *gyp = t.gy + k;
      int i = 0;
      for (; i + 8 < row; i += 8) {
        const float32x4_t va = sample(r0, r1, i), vb = sample(r0, r1, i + 4);
        accumulate(a, va, vp + i, gxp + i, gyp + i);
        accumulate(b, vb, vp + i + 4, gxp + i + 4, gyp + i + 4);
      }
      if (i + 8 == row) {  // the row ends in a pair
        const float32x4_t va = sample(r0, r1, i), vb = masked(sample(r0, r1, i + 4));
        accumulate(a, va, vp + i, gxp + i, gyp + i);
        accumulate(b, vb, vp + i + 4, gxp + i + 4, gyp + i + 4);
      } else {  // or in one vector
        accumulate(a, masked(sample(r0, r1, i)), vp + i, gxp + i, gyp + i);
      }
    }
    LkWindowSums s;
    s.j = vaddvq_f32(vaddq_f32(a.j, b.j)), s.jj = vaddvq_f32(vaddq_f32(a.jj, b.jj));
    s.ij = vaddvq_f32(vaddq_f32(a.ij, b.ij));
    s.gxj = vaddvq_f32(vaddq_f32(a.gx, b.gx)), s.gyj = vaddvq_f32(vaddq_f32(a.gy, b.gy));
    return s;
  }, result);
}

}  // namespace xfeat::kernels
