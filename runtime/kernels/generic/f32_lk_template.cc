// The Lucas–Kanade template of one point on one level: the window of `prev` around the point,
// bilinearly sampled, with Scharr gradients and the structure tensor's inverse. Shared by every
// f32_lk_iterate variant (it runs once per point and level; the iterations are the hot part).
#include <cassert>
#include <cmath>
#include <cstddef>

#include "runtime/kernels/generic/kernels.h"

namespace xfeat::kernels {
namespace {

// Below this smallest eigenvalue (grey^2 / px^2 per window pixel) the tensor is numerically
// singular; trackers reject far weaker templates with their own threshold.
constexpr double kSingularEigenvalue = 1e-6;

}  // namespace

void f32_lk_template__generic(const LkPlane& prev, float px, float py, int half_window, float* scratch,
                              LkTemplate* t) {
  assert(half_window >= 1 && scratch != nullptr && t != nullptr);
  assert(prev.pad >= lk_required_pad(half_window) && lk_in_view(prev, px, py));
  const int n = 2 * half_window + 1, m = n + 2;
  const float fx0 = std::floor(px), fy0 = std::floor(py);
  const float ax = px - fx0, ay = py - fy0;
  const float w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay), w10 = (1 - ax) * ay, w11 = ax * ay;
  const int x0 = static_cast<int>(fx0), y0 = static_cast<int>(fy0);

  float* bordered = scratch;  // m x m, the window plus its one-pixel gradient border
  for (int j = 0; j < m; ++j) {
    const float* r0 = prev.data + static_cast<ptrdiff_t>(y0 - half_window - 1 + j) * prev.stride + (x0 - half_window - 1);
    const float* r1 = r0 + prev.stride;
    for (int i = 0; i < m; ++i) bordered[j * m + i] = w00 * r0[i] + w01 * r0[i + 1] + w10 * r1[i] + w11 * r1[i + 1];
  }
  double sum = 0;
  for (int j = 1; j <= n; ++j)
    for (int i = 1; i <= n; ++i) sum += bordered[j * m + i];
  const int area = n * n;
  const float mean = static_cast<float>(sum / area);

  float* values = scratch + lk_window_offset(half_window);
  float* gx = values + area;
  float* gy = gx + area;
  double a11 = 0, a12 = 0, a22 = 0, sgx = 0, sgy = 0, sgxi = 0, sgyi = 0, var = 0;
  for (int j = 0; j < n; ++j) {
    const float* up = bordered + j * m;
    const float* mid = up + m;
    const float* down = mid + m;
    for (int i = 0; i < n; ++i) {
      // Scharr, normalised to grey levels per pixel.
      const float dx = (3 * (up[i + 2] - up[i]) + 10 * (mid[i + 2] - mid[i]) + 3 * (down[i + 2] - down[i])) / 32;
      const float dy = (3 * (down[i] - up[i]) + 10 * (down[i + 1] - up[i + 1]) + 3 * (down[i + 2] - up[i + 2])) / 32;
      const float v = mid[i + 1] - mean;
      const int k = j * n + i;
      values[k] = v, gx[k] = dx, gy[k] = dy;
      a11 += double(dx) * dx, a12 += double(dx) * dy, a22 += double(dy) * dy;
      sgx += dx, sgy += dy, sgxi += double(dx) * v, sgyi += double(dy) * v, var += double(v) * v;
    }
  }
  t->half_window = half_window;
  t->mean = mean;
  t->variance = static_cast<float>(var / area);
  t->sum_gx = static_cast<float>(sgx), t->sum_gy = static_cast<float>(sgy);
  t->sum_gxi = static_cast<float>(sgxi), t->sum_gyi = static_cast<float>(sgyi);
  const double min_eig = (a11 + a22 - std::sqrt((a11 - a22) * (a11 - a22) + 4 * a12 * a12)) / (2.0 * area);
  const double det = a11 * a22 - a12 * a12;
  t->min_eigenvalue = static_cast<float>(min_eig);
  t->degenerate = !(min_eig > kSingularEigenvalue) || !(det > 0);
  if (t->degenerate) {
    t->inv_a11 = t->inv_a12 = t->inv_a22 = 0;
    return;
  }
  t->inv_a11 = static_cast<float>(a22 / det);
  t->inv_a12 = static_cast<float>(-a12 / det);
  t->inv_a22 = static_cast<float>(a11 / det);
}

}  // namespace xfeat::kernels
