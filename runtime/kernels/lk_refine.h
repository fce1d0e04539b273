// The contract of the Lucas–Kanade refinement kernels (generic/f32_lk_template.cc and
// generic/f32_lk_iterate.cc, the specification, and their SIMD variants): one point, one pyramid
// level, forward-additive iterations of the classical pyramidal tracker (Bouguet's, as OpenCV's
// calcOpticalFlowPyrLK) with a gain and bias compensated residual, so an exposure change between
// the frames does not move the point.
// Host and device code: no intrinsics.
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>

#include "xfeat/lk_tracker_options.h"

namespace xfeat::kernels {

// One pyramid level: `data` points at pixel (0, 0) of a plane of floats, rows `stride` floats
// apart, readable `pad` pixels beyond every edge (the tracker's pyramid replicates the border there).
// `gx` and `gy`, laid out alike, are its Scharr gradients (f32_scharr_gradients), readable `pad` - 1
// pixels beyond every edge; only the template reads them.
struct LkPlane {
  const float* data = nullptr;
  const float* gx = nullptr;
  const float* gy = nullptr;
  int width = 0, height = 0;
  int stride = 0;
  int pad = 0;
};

using LkParams = LkRefineParams;  // xfeat/lk_tracker_options.h

enum LkStatus : int {
  kLkConverged = 0,      // the last step was below epsilon
  kLkMaxIterations = 1,  // stopped by the budget (the position is still the best estimate)
  kLkDegenerate = 2,     // flat or one-dimensional template: the structure tensor is singular
  kLkOutOfView = 3,      // the position left the level (more than one pixel beyond an edge)
};

struct LkResult {
  float x = 0, y = 0;          // the refined position in `cur`, level pixels
  float min_eigenvalue = 0;    // of the template's structure tensor over the window area, (grey/px)^2
  float correlation = 0;       // zero-mean normalised cross-correlation template/patch, in [-1, 1]
  int iterations = 0;
  int status = kLkDegenerate;
};

// A template: the window of `prev` and of its gradient planes around the point, with the sums of
// it the iterations need. A point on a pixel is read in place from the planes; elsewhere the window
// is bilinearly resampled into the caller's scratch (lk_template_scratch_floats).
struct LkTemplate {
  int half_window = 0;
  const float *values = nullptr, *gx = nullptr, *gy = nullptr;  // the window's top-left pixel
  int stride = 0;                 // floats from one row of the window to the next
  float mean = 0, variance = 0;   // of the template's values
  float sum_gx = 0, sum_gy = 0;   // sum of the gradients
  float sum_gxi = 0, sum_gyi = 0; // sum of gradient times centred value
  float inv_a11 = 0, inv_a12 = 0, inv_a22 = 0;  // the structure tensor's inverse (0 when degenerate)
  float min_eigenvalue = 0;       // of the structure tensor over the window area
  bool degenerate = true;
};

// The window: (2 * half_window + 1)^2 pixels. SIMD variants read its rows as whole vectors of four,
// lk_window_row(half_window) floats, and mask the pixels past the window.
constexpr int lk_window_side(int half_window) { return 2 * half_window + 1; }
constexpr int lk_window_row(int half_window) { return (lk_window_side(half_window) + 3) / 4 * 4; }
constexpr int lk_window_area(int half_window) { return lk_window_side(half_window) * lk_window_side(half_window); }

// Pixels a point must keep from the padded plane's edge: a point in view (lk_in_view) reads its
// window and the bilinear neighbour up to half_window + 2 pixels beyond an edge (the gradients
// there need one more), and a SIMD variant's last vector of a row up to three more.
// A plane needs pad >= lk_required_pad(half_window).
constexpr int lk_required_pad(int half_window) { return half_window + 5; }

// Scratch floats a resampled template needs: its three arrays, rows of lk_window_row floats.
constexpr int lk_template_scratch_floats(int half_window) {
  return 3 * lk_window_side(half_window) * lk_window_row(half_window);
}

// Whether a point at (x, y) on `plane` is in view: within one pixel of the level.
inline bool lk_in_view(const LkPlane& plane, float x, float y) {
  return x >= -1.0f && y >= -1.0f && x <= static_cast<float>(plane.width) && y <= static_cast<float>(plane.height);
}

// The window sums one iteration needs, J the current frame's window centred on the template's mean:
// sum J, J^2, template value * J (uncentred values: lk_iterate centres it), x and y gradient * J.
struct LkWindowSums {
  float j = 0, jj = 0, ij = 0, gxj = 0, gyj = 0;
};

// The sums over the window a template is made of (f32_lk_template variants), its values taken
// relative to a shift c (the centre pixel's value, so that sums of squares do not cancel): the
// structure tensor, sums of gradients, of values, of their squares and of gradient times value.
struct LkTemplateSums {
  double a11 = 0, a12 = 0, a22 = 0, gx = 0, gy = 0, v = 0, vv = 0, gxv = 0, gyv = 0;
};

// The template from its window (t->values, gx, gy, stride set) and sums: mean, variance, the
// structure tensor's smallest eigenvalue and inverse.
inline void lk_template_from_sums(int half_window, float shift, const LkTemplateSums& s, LkTemplate* t) {
  // Below this smallest eigenvalue (grey^2 / px^2 per window pixel) the tensor is numerically
  // singular; trackers reject far weaker templates with their own threshold.
  constexpr double kSingularEigenvalue = 1e-6;
  const double area = lk_window_area(half_window), mean = s.v / area;  // relative to the shift
  t->half_window = half_window;
  t->mean = static_cast<float>(mean + shift);
  t->variance = static_cast<float>(std::max(s.vv / area - mean * mean, 0.0));
  t->sum_gx = static_cast<float>(s.gx), t->sum_gy = static_cast<float>(s.gy);
  t->sum_gxi = static_cast<float>(s.gxv - mean * s.gx), t->sum_gyi = static_cast<float>(s.gyv - mean * s.gy);
  const double min_eig = (s.a11 + s.a22 - std::sqrt((s.a11 - s.a22) * (s.a11 - s.a22) + 4 * s.a12 * s.a12)) / (2.0 * area);
  const double det = s.a11 * s.a22 - s.a12 * s.a12;
  t->min_eigenvalue = static_cast<float>(min_eig);
  t->degenerate = !(min_eig > kSingularEigenvalue) || !(det > 0);
  if (t->degenerate) {
    t->inv_a11 = t->inv_a12 = t->inv_a22 = 0;
    return;
  }
  t->inv_a11 = static_cast<float>(s.a22 / det);
  t->inv_a12 = static_cast<float>(-s.a12 / det);
  t->inv_a22 = static_cast<float>(s.a11 / det);
}

// The bilinear weights of a sampling position's fraction, and the offset of its window's top-left
// pixel (half_window up and left of the position's integer part) from pixel (0, 0). A position on
// a pixel has the weights 1, 0, 0, 0.
struct LkBilinear {
  ptrdiff_t top_left;
  float w00, w01, w10, w11;
};
inline LkBilinear lk_bilinear(const LkPlane& plane, float x, float y, int half_window) {
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const float ax = x - fx0, ay = y - fy0;
  return LkBilinear{static_cast<ptrdiff_t>(static_cast<int>(fy0) - half_window) * plane.stride +
                        (static_cast<int>(fx0) - half_window),
                    (1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
}

// Where every f32_lk_template variant starts: a point on a pixel (bilinear weights 1, 0, 0, 0)
// has its template pointed at the planes, and true is returned; otherwise at `scratch`, where the
// variant resamples the window's three arrays (rows of lk_window_row floats), and false.
inline bool lk_template_window(const LkPlane& prev, const LkBilinear& b, int half_window, float* scratch,
                               LkTemplate* t) {
  assert(half_window >= 1 && t != nullptr && prev.gx != nullptr && prev.gy != nullptr);
  assert(prev.pad >= lk_required_pad(half_window));
  if (b.w00 == 1.0f) {
    t->values = prev.data + b.top_left, t->gx = prev.gx + b.top_left, t->gy = prev.gy + b.top_left;
    t->stride = prev.stride;
    return true;
  }
  assert(scratch != nullptr);
  const int size = lk_window_side(half_window) * lk_window_row(half_window);
  t->values = scratch, t->gx = scratch + size, t->gy = scratch + 2 * size, t->stride = lk_window_row(half_window);
  return false;
}

// The iteration loop every f32_lk_iterate variant shares (generic/f32_lk_iterate.cc documents
// it); a variant supplies only `window_sums(const LkBilinear&) -> LkWindowSums`, the hot loop.
template <class WindowSums>
void lk_iterate(const LkPlane& cur, const LkTemplate& t, float guess_x, float guess_y, const LkParams& params,
                WindowSums&& window_sums, LkResult* result) {
  const int hw = t.half_window, area = (2 * hw + 1) * (2 * hw + 1);
  LkResult r;
  r.x = guess_x, r.y = guess_y;
  r.min_eigenvalue = t.min_eigenvalue;
  if (t.degenerate) {
    *result = r;  // status kLkDegenerate
    return;
  }
  r.status = kLkMaxIterations;
  float prev_dx = 0, prev_dy = 0;
  // The last window's sums: its correlation is the result's, computed once after the loop (a
  // division and a square root per iteration otherwise, for a value every later one overwrites).
  LkWindowSums last;
  float last_var_j = 0;
  bool last_textured = false;
  for (int it = 0; it < params.max_iterations; ++it) {
    if (!lk_in_view(cur, r.x, r.y)) {
      r.status = kLkOutOfView;
      break;
    }
    const LkWindowSums s = window_sums(lk_bilinear(cur, r.x, r.y, hw));
    const float mean_j = s.j / area;
    const float var_j = s.jj / area - mean_j * mean_j;
    const bool textured = var_j > 1e-6f * (t.variance + 1.0f);
    const float gain = textured ? std::sqrt(t.variance / var_j) : 1.0f;
    last = s, last_var_j = var_j, last_textured = textured;
    const float bx = gain * (s.gxj - mean_j * t.sum_gx) - t.sum_gxi;
    const float by = gain * (s.gyj - mean_j * t.sum_gy) - t.sum_gyi;
    const float dx = -(t.inv_a11 * bx + t.inv_a12 * by);
    const float dy = -(t.inv_a12 * bx + t.inv_a22 * by);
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
  if (r.iterations > 0) {
    const float covariance = (last.ij - t.mean * last.j) / area;  // sum of (I - mean) (J - mean) / area
    r.correlation = last_textured && t.variance > 0 ? covariance / std::sqrt(t.variance * last_var_j) : 0.0f;
  }
  *result = r;
}

}  // namespace xfeat::kernels
