// Lucas–Kanade iterations of one point on one level against its template (f32_lk_template): the
// specification for every SIMD f32_lk_iterate.
//
// The residual is gain * (J - mean J) - (I - mean I) over the window, gain = std I / std J, so a
// change of exposure (gain and offset) between the frames leaves the solution where it is; the
// step is -A^-1 sum(grad I * residual), A the template's structure tensor (forward-additive with
// the template's gradients, as OpenCV's tracker). Every pixel of the window shares the sampling
// position's fraction, so bilinear sampling is four fixed weights per iteration. The loop
// (lk_iterate, lk_refine.h) is shared; this file supplies the window sums, in row order.
#include <cassert>
#include <cstddef>

#include "runtime/kernels/generic/kernels.h"

namespace xfeat::kernels {

void f32_lk_iterate__generic(const LkPlane& cur, const LkTemplate& t, float guess_x, float guess_y,
                             const LkParams& params, LkResult* result) {
  assert(result != nullptr && t.half_window >= 1);
  assert(cur.pad >= lk_required_pad(t.half_window));
  const int n = lk_window_side(t.half_window), stride = cur.stride;
  const float mean = t.mean;
  lk_iterate(cur, t, guess_x, guess_y, params, [&](const LkBilinear& at) {
    const float* top_left = cur.data + at.top_left;
    LkWindowSums s;
    for (int j = 0; j < n; ++j) {
      const float* r0 = top_left + static_cast<ptrdiff_t>(j) * stride;
      const float* r1 = r0 + stride;
      const ptrdiff_t k0 = static_cast<ptrdiff_t>(j) * t.stride;
      for (int i = 0; i < n; ++i) {
        const float v = at.w00 * r0[i] + at.w01 * r0[i + 1] + at.w10 * r1[i] + at.w11 * r1[i + 1] - mean;
        s.j += v, s.jj += v * v, s.ij += t.values[k0 + i] * v, s.gxj += t.gx[k0 + i] * v, s.gyj += t.gy[k0 + i] * v;
      }
    }
    return s;
  }, result);
}

}  // namespace xfeat::kernels
