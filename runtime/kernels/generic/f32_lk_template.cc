// The Lucas–Kanade template of one point on one level: the window of `prev` and of its Scharr
// gradient planes around the point (in place on a pixel, else bilinearly resampled into scratch),
// and the structure tensor's inverse (lk_template_from_sums). The specification for every SIMD
// f32_lk_template: sums in double, in row order.
#include <cassert>
#include <cmath>
#include <cstddef>

#include "runtime/kernels/generic/kernels.h"

namespace xfeat::kernels {
namespace {

// Row j of the window of `plane` at `top_left`, resampled by `b` into out[0, n); out[n, row) zero.
void resample_row(const float* plane, ptrdiff_t top_left, int stride, int j, int n, int row, const LkBilinear& b,
                  float* out) {
  const float* r0 = plane + top_left + static_cast<ptrdiff_t>(j) * stride;
  const float* r1 = r0 + stride;
  for (int i = 0; i < n; ++i) out[i] = b.w00 * r0[i] + b.w01 * r0[i + 1] + b.w10 * r1[i] + b.w11 * r1[i + 1];
  for (int i = n; i < row; ++i) out[i] = 0;
}

}  // namespace

void f32_lk_template__generic(const LkPlane& prev, float x, float y, int half_window, float* scratch,
                              LkTemplate* t) {
  assert(lk_in_view(prev, x, y));
  const int n = lk_window_side(half_window), row = lk_window_row(half_window);
  const LkBilinear b = lk_bilinear(prev, x, y, half_window);
  if (!lk_template_window(prev, b, half_window, scratch, t)) {
    for (int j = 0; j < n; ++j) {
      resample_row(prev.data, b.top_left, prev.stride, j, n, row, b, scratch + j * row);
      resample_row(prev.gx, b.top_left, prev.stride, j, n, row, b, scratch + (n + j) * row);
      resample_row(prev.gy, b.top_left, prev.stride, j, n, row, b, scratch + (2 * n + j) * row);
    }
  }
  const float shift = t->values[static_cast<ptrdiff_t>(half_window) * t->stride + half_window];
  LkTemplateSums s;
  for (int j = 0; j < n; ++j) {
    const ptrdiff_t k = static_cast<ptrdiff_t>(j) * t->stride;
    for (int i = 0; i < n; ++i) {
      const double v = t->values[k + i] - shift, dx = t->gx[k + i], dy = t->gy[k + i];
      s.a11 += dx * dx, s.a12 += dx * dy, s.a22 += dy * dy, s.gx += dx, s.gy += dy;
      s.v += v, s.vv += v * v, s.gxv += dx * v, s.gyv += dy * v;
    }
  }
  lk_template_from_sums(half_window, shift, s, t);
}

}  // namespace xfeat::kernels
