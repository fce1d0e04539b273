// NEON Lucas–Kanade template, as f32_lk_template__generic: the resampling and the window's sums
// in one pass, four pixels at a time over whole rows of vectors (lk_window_row), the pixels past
// the window masked to zero, the sums in float lanes added up in double at the end. Differs from the generic
// kernel's double sums by rounding: tested against it (tests/kernels/neon_lk_test.cc).
#include <arm_neon.h>

#include <cassert>
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"

namespace xfeat::kernels {
namespace {

inline float32x4_t and_mask(float32x4_t v, uint32x4_t mask) {
  return vreinterpretq_f32_u32(vandq_u32(vreinterpretq_u32_f32(v), mask));
}

inline double sum_lanes(float32x4_t v) {
  return (double(vgetq_lane_f32(v, 0)) + vgetq_lane_f32(v, 1)) + (double(vgetq_lane_f32(v, 2)) + vgetq_lane_f32(v, 3));
}

struct Weights {
  float32x4_t w00, w01, w10, w11;
};

// Four pixels of a plane at r0 (row y) and r0 + stride (row y + 1), bilinearly: two independent
// halves, for the in-order A53.
inline float32x4_t bilinear(const float* r0, ptrdiff_t stride, const Weights& w) {
  const float32x4_t upper = vfmaq_f32(vmulq_f32(w.w00, vld1q_f32(r0)), w.w01, vld1q_f32(r0 + 1));
  const float32x4_t lower = vfmaq_f32(vmulq_f32(w.w10, vld1q_f32(r0 + stride)), w.w11, vld1q_f32(r0 + stride + 1));
  return vaddq_f32(upper, lower);
}

}  // namespace

void f32_lk_template__neon_x4(const LkPlane& prev, float x, float y, int half_window, float* scratch,
                              LkTemplate* t) {
  assert(lk_in_view(prev, x, y));
  const int n = lk_window_side(half_window), row = lk_window_row(half_window);
  const float lane_index[4] = {0, 1, 2, 3};
  const uint32x4_t all = vdupq_n_u32(~0u);
  const uint32x4_t last = vcltq_f32(vld1q_f32(lane_index), vdupq_n_f32(static_cast<float>(n - (row - 4))));
  const LkBilinear b = lk_bilinear(prev, x, y, half_window);
  const bool in_place = lk_template_window(prev, b, half_window, scratch, t);
  const float *values = t->values, *gx = t->gx, *gy = t->gy;
  const ptrdiff_t stride = t->stride;
  // The centre pixel's value, as the resampling below computes it.
  const float* centre = prev.data + b.top_left + half_window * static_cast<ptrdiff_t>(prev.stride) + half_window;
  const float shift = in_place ? *centre
                               : (b.w00 * centre[0] + b.w01 * centre[1]) + (b.w10 * centre[prev.stride] +
                                                                             b.w11 * centre[prev.stride + 1]);
  const float32x4_t vshift = vdupq_n_f32(shift), zero = vdupq_n_f32(0);
  float32x4_t a11 = zero, a12 = zero, a22 = zero, sgx = zero, sgy = zero, sv = zero, svv = zero, sgxv = zero,
              sgyv = zero;
  const auto accumulate = [&](float32x4_t v, float32x4_t dx, float32x4_t dy) {
    a11 = vfmaq_f32(a11, dx, dx), a12 = vfmaq_f32(a12, dx, dy), a22 = vfmaq_f32(a22, dy, dy);
    sgx = vaddq_f32(sgx, dx), sgy = vaddq_f32(sgy, dy);
    sv = vaddq_f32(sv, v), svv = vfmaq_f32(svv, v, v);
    sgxv = vfmaq_f32(sgxv, dx, v), sgyv = vfmaq_f32(sgyv, dy, v);
  };
  if (in_place) {
    for (int j = 0; j < n; ++j) {
      const ptrdiff_t r = j * stride;
      for (int i = 0; i < row; i += 4) {
        const uint32x4_t mask = i + 4 == row ? last : all;
        accumulate(and_mask(vsubq_f32(vld1q_f32(values + r + i), vshift), mask), and_mask(vld1q_f32(gx + r + i), mask),
                   and_mask(vld1q_f32(gy + r + i), mask));
      }
    }
  } else {  // resampled into scratch and summed in one pass
    const Weights w{vdupq_n_f32(b.w00), vdupq_n_f32(b.w01), vdupq_n_f32(b.w10), vdupq_n_f32(b.w11)};
    const ptrdiff_t plane_stride = prev.stride;
    float *out_values = scratch, *out_gx = scratch + n * row, *out_gy = scratch + 2 * n * row;
    // Locals, and the three samples before their stores: stores through float* may alias the
    // planes and `prev`, which would otherwise reload the pointers and serialise the chains.
    const float *data = prev.data + b.top_left, *plane_gx = prev.gx + b.top_left, *plane_gy = prev.gy + b.top_left;
    for (int j = 0, k = 0; j < n; ++j) {
      const ptrdiff_t r = j * plane_stride;
      for (int i = 0; i < row; i += 4, k += 4) {
        const uint32x4_t mask = i + 4 == row ? last : all;
        const float32x4_t v = and_mask(bilinear(data + r + i, plane_stride, w), mask);
        const float32x4_t dx = and_mask(bilinear(plane_gx + r + i, plane_stride, w), mask);
        const float32x4_t dy = and_mask(bilinear(plane_gy + r + i, plane_stride, w), mask);
        vst1q_f32(out_values + k, v), vst1q_f32(out_gx + k, dx), vst1q_f32(out_gy + k, dy);
        accumulate(and_mask(vsubq_f32(v, vshift), mask), dx, dy);
      }
    }
  }
  LkTemplateSums s;
  s.a11 = sum_lanes(a11), s.a12 = sum_lanes(a12), s.a22 = sum_lanes(a22), s.gx = sum_lanes(sgx), s.gy = sum_lanes(sgy);
  s.v = sum_lanes(sv), s.vv = sum_lanes(svv), s.gxv = sum_lanes(sgxv), s.gyv = sum_lanes(sgyv);
  lk_template_from_sums(half_window, shift, s, t);
}

}  // namespace xfeat::kernels
