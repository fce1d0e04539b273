// Lucas–Kanade iterations of one point on one level against its template (f32_lk_template): the
// specification for every SIMD f32_lk_iterate.
//
// The residual is gain * (J - mean J) - (I - mean I) over the window, gain = std I / std J, so a
// change of exposure (gain and offset) between the frames leaves the solution where it is; the
// step is -A^-1 sum(grad I * residual), A the template's structure tensor (forward-additive with
// the template's gradients, as OpenCV's tracker). Every pixel of the window shares the sampling
// position's fraction, so bilinear sampling is four fixed weights per iteration.
#include <cassert>
#include <cmath>
#include <cstddef>

#include "runtime/kernels/generic/kernels.h"

namespace xfeat::kernels {

void f32_lk_iterate__generic(const LkPlane& cur, const LkTemplate& t, const float* scratch, float guess_x,
                             float guess_y, const LkParams& params, LkResult* result) {
  assert(scratch != nullptr && result != nullptr && t.half_window >= 1);
  assert(cur.pad >= lk_required_pad(t.half_window));
  const int hw = t.half_window, n = 2 * hw + 1, area = n * n;
  const float* values = scratch + lk_window_offset(hw);
  const float* gx = values + area;
  const float* gy = gx + area;
  LkResult r;
  r.x = guess_x, r.y = guess_y;
  r.min_eigenvalue = t.min_eigenvalue;
  if (t.degenerate) {
    *result = r;  // status kLkDegenerate
    return;
  }
  r.status = kLkMaxIterations;
  float prev_dx = 0, prev_dy = 0;
  for (int it = 0; it < params.max_iterations; ++it) {
    if (!lk_in_view(cur, r.x, r.y)) {
      r.status = kLkOutOfView;
      break;
    }
    const float fx0 = std::floor(r.x), fy0 = std::floor(r.y);
    const float ax = r.x - fx0, ay = r.y - fy0;
    const float w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay), w10 = (1 - ax) * ay, w11 = ax * ay;
    const float* base = cur.data + static_cast<ptrdiff_t>(static_cast<int>(fy0) - hw) * cur.stride +
                        (static_cast<int>(fx0) - hw);
    // Sums of J (centred on the template's mean, so they stay small), J^2, I*J, gx*J, gy*J.
    float sj = 0, sjj = 0, sij = 0, sgxj = 0, sgyj = 0;
    for (int j = 0; j < n; ++j) {
      const float* r0 = base + static_cast<ptrdiff_t>(j) * cur.stride;
      const float* r1 = r0 + cur.stride;
      const int k0 = j * n;
      for (int i = 0; i < n; ++i) {
        const float v = w00 * r0[i] + w01 * r0[i + 1] + w10 * r1[i] + w11 * r1[i + 1] - t.mean;
        sj += v, sjj += v * v, sij += values[k0 + i] * v, sgxj += gx[k0 + i] * v, sgyj += gy[k0 + i] * v;
      }
    }
    const float mean_j = sj / area;
    const float var_j = sjj / area - mean_j * mean_j;
    const bool textured = var_j > 1e-6f * (t.variance + 1.0f);
    const float gain = textured ? std::sqrt(t.variance / var_j) : 1.0f;
    r.correlation = textured && t.variance > 0 ? (sij / area) / std::sqrt(t.variance * var_j) : 0.0f;
    const float bx = gain * (sgxj - mean_j * t.sum_gx) - t.sum_gxi;
    const float by = gain * (sgyj - mean_j * t.sum_gy) - t.sum_gyi;
    float dx = -(t.inv_a11 * bx + t.inv_a12 * by);
    float dy = -(t.inv_a12 * bx + t.inv_a22 * by);
    r.iterations = it + 1;
    // A step that undoes the last one oscillates about the optimum: take the midpoint and stop.
    if (it > 0 && std::fabs(dx + prev_dx) < params.epsilon && std::fabs(dy + prev_dy) < params.epsilon) {
      r.x += dx / 2, r.y += dy / 2;
      r.status = kLkConverged;
      break;
    }
    r.x += dx, r.y += dy;
    if (dx * dx + dy * dy < params.epsilon * params.epsilon) {
      r.status = kLkConverged;
      break;
    }
    prev_dx = dx, prev_dy = dy;
  }
  *result = r;
}

}  // namespace xfeat::kernels
