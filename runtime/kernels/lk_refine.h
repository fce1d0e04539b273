// The contract of the Lucas–Kanade refinement kernels (generic/f32_lk_refine.cc, the
// specification, and its SIMD variants): one point, one pyramid level, forward-additive iterations
// of the classical pyramidal tracker (Bouguet's, as OpenCV's calcOpticalFlowPyrLK) with a gain and
// bias compensated residual, so an exposure change between the frames does not move the point.
// Host and device code: no intrinsics.
#pragma once

#include <cmath>
#include <cstddef>

#include "xfeat/lk_tracker_options.h"

namespace xfeat::kernels {

// One pyramid level: `data` points at pixel (0, 0) of a plane of floats, rows `stride` floats
// apart, readable `pad` pixels beyond every edge (the tracker's pyramid replicates the border there).
struct LkPlane {
  const float* data = nullptr;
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

// What f32_lk_template leaves for f32_lk_iterate besides the arrays in scratch: the window's sums
// (template values centred on their mean) and the inverse of its structure tensor.
struct LkTemplate {
  int half_window = 0;
  float mean = 0, variance = 0;   // of the template's values
  float sum_gx = 0, sum_gy = 0;   // sum of the gradients
  float sum_gxi = 0, sum_gyi = 0; // sum of gradient times centred template
  float inv_a11 = 0, inv_a12 = 0, inv_a22 = 0;  // the structure tensor's inverse (0 when degenerate)
  float min_eigenvalue = 0;       // of the structure tensor over the window area
  bool degenerate = true;
};

// Where the window's arrays sit in scratch, after the bordered template: centred values, x and y
// gradients, (2 * half_window + 1)^2 floats each, row-major.
constexpr int lk_window_offset(int half_window) { return (2 * half_window + 3) * (2 * half_window + 3); }
constexpr int lk_window_area(int half_window) { return (2 * half_window + 1) * (2 * half_window + 1); }

// Pixels a point must keep from the padded plane's edge: the template's one-pixel gradient border
// plus the bilinear neighbour. A plane needs pad >= lk_required_pad(half_window).
constexpr int lk_required_pad(int half_window) { return half_window + 3; }

// Scratch floats one call needs: the template with its gradient border, then its values and two
// gradients over the window.
constexpr int lk_scratch_floats(int half_window) {
  return (2 * half_window + 3) * (2 * half_window + 3) + 3 * (2 * half_window + 1) * (2 * half_window + 1);
}

// Whether a point at (x, y) on `plane` is in view: within one pixel of the level.
inline bool lk_in_view(const LkPlane& plane, float x, float y) {
  return x >= -1.0f && y >= -1.0f && x <= static_cast<float>(plane.width) && y <= static_cast<float>(plane.height);
}

// The template's window arrays in scratch (lk_window_offset): centred values, x and y gradients.
struct LkWindow {
  int n;  // pixels per side
  const float *values, *gx, *gy;
};
inline LkWindow lk_window(const LkTemplate& t, const float* scratch) {
  const int n = 2 * t.half_window + 1;
  const float* values = scratch + lk_window_offset(t.half_window);
  return LkWindow{n, values, values + n * n, values + 2 * n * n};
}

// The window sums one iteration needs, J the current frame's window centred on the template's mean:
// sum J, J^2, template * J, x gradient * J, y gradient * J.
struct LkWindowSums {
  float j = 0, jj = 0, ij = 0, gxj = 0, gyj = 0;
};

// Where an iteration samples: the window's top-left pixel (at offset -half_window from the
// position's integer part) and the bilinear weights every pixel of the window shares.
struct LkSampling {
  const float* top_left;
  float w00, w01, w10, w11;
};

// The iteration loop every f32_lk_iterate variant shares (generic/f32_lk_iterate.cc documents
// it); a variant supplies only `window_sums(const LkSampling&) -> LkWindowSums`, the hot loop.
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
  for (int it = 0; it < params.max_iterations; ++it) {
    if (!lk_in_view(cur, r.x, r.y)) {
      r.status = kLkOutOfView;
      break;
    }
    const float fx0 = std::floor(r.x), fy0 = std::floor(r.y);
    const float ax = r.x - fx0, ay = r.y - fy0;
    LkSampling at;
    at.top_left = cur.data + static_cast<ptrdiff_t>(static_cast<int>(fy0) - hw) * cur.stride + (static_cast<int>(fx0) - hw);
    at.w00 = (1 - ax) * (1 - ay), at.w01 = ax * (1 - ay), at.w10 = (1 - ax) * ay, at.w11 = ax * ay;
    const LkWindowSums s = window_sums(at);
    const float mean_j = s.j / area;
    const float var_j = s.jj / area - mean_j * mean_j;
    const bool textured = var_j > 1e-6f * (t.variance + 1.0f);
    const float gain = textured ? std::sqrt(t.variance / var_j) : 1.0f;
    r.correlation = textured && t.variance > 0 ? (s.ij / area) / std::sqrt(t.variance * var_j) : 0.0f;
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
  *result = r;
}

}  // namespace xfeat::kernels
