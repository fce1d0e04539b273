// The contract of the Lucas–Kanade refinement kernels (generic/f32_lk_refine.cc, the
// specification, and its SIMD variants): one point, one pyramid level, forward-additive iterations
// of the classical pyramidal tracker (Bouguet's, as OpenCV's calcOpticalFlowPyrLK) with a gain and
// bias compensated residual, so an exposure change between the frames does not move the point.
// Host and device code: no intrinsics.
#pragma once

namespace xfeat::kernels {

// One pyramid level: `data` points at pixel (0, 0) of a plane of floats, rows `stride` floats
// apart, readable `pad` pixels beyond every edge (the tracker's pyramid replicates the border there).
struct LkPlane {
  const float* data = nullptr;
  int width = 0, height = 0;
  int stride = 0;
  int pad = 0;
};

struct LkParams {
  int half_window = 10;     // the window is (2 * half_window + 1)^2 pixels
  int max_iterations = 20;  // per level
  float epsilon = 0.01f;    // stop when a step is shorter than this, in level pixels
};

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

}  // namespace xfeat::kernels
