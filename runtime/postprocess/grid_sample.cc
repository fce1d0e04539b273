#include "runtime/postprocess/grid_sample.h"

#include <cassert>
#include <cmath>

namespace xfeat {

namespace {

// Cubic convolution constant of PyTorch's bicubic grid_sample (and of OpenCV's INTER_CUBIC).
constexpr float kCubicA = -0.75f;

// Tested in float, before any cast to int: a coordinate far outside the map stays defined.
bool inside(float index, int size) { return index > -1.0f && index < static_cast<float>(size); }

// Cubic convolution kernel for 1 <= |x| <= 2: ((A x - 5A) x + 8A) x - 4A, every step rounded
// (the reference fused none of these).
float cubic_far(float x) {
  const float a = kCubicA;
  return ((a * x - 5.0f * a) * x + 8.0f * a) * x - 4.0f * a;
}

// Cubic convolution kernel for |x| <= 1: ((A + 2) x - (A + 3)) x x + 1, both adds fused.
float cubic_near(float x) {
  const float a = kCubicA;
  return std::fma(std::fma(a + 2.0f, x, -(a + 3.0f)) * x, x, 1.0f);
}

// Weights of the taps at floor-1 .. floor+2 for a fractional offset t in [0, 1). The arguments
// are ATen's vectorised ones: its scalar fallback writes (1 - t) + 1, which rounds differently.
void cubic_coefficients(float t, float coeffs[4]) {
  coeffs[0] = cubic_far(t + 1.0f);
  coeffs[1] = cubic_near(t);
  coeffs[2] = cubic_near(1.0f - t);
  coeffs[3] = cubic_far(2.0f - t);
}

// Interpolation along x of one row of four taps: c0 v0 + c1 v1 + c2 v2 + c3 v3, where only the
// first addition was fused in the reference.
float interpolate_row(const float c[4], const float v[4]) {
  return std::fma(c[0], v[0], c[1] * v[1]) + c[2] * v[2] + c[3] * v[3];
}

// Interpolation along y of the four row results: every addition after the first product fused.
float interpolate_column(const float c[4], const float r[4]) {
  return std::fma(c[3], r[3], std::fma(c[2], r[2], std::fma(c[1], r[1], c[0] * r[0])));
}

}  // namespace

float sample_nearest(const float* map, int w, int h, float gx, float gy) {
  assert(map && w > 0 && h > 0);
  // nearbyint under the default rounding mode is round-half-to-even, like ATen's Vec::round.
  const float x = std::nearbyint(source_from_grid(gx, w));
  const float y = std::nearbyint(source_from_grid(gy, h));
  if (!inside(x, w) || !inside(y, h)) return 0.0f;
  return map[static_cast<int>(y) * w + static_cast<int>(x)];
}

float sample_bilinear(const float* map, int w, int h, float gx, float gy) {
  assert(map && w > 0 && h > 0);
  const float x = source_from_grid(gx, w);
  const float y = source_from_grid(gy, h);
  const float x_west = std::floor(x), y_north = std::floor(y);
  const float to_west = x - x_west, to_east = 1.0f - to_west;
  const float to_north = y - y_north, to_south = 1.0f - to_north;
  const float x_east = x_west + 1.0f, y_south = y_north + 1.0f;

  auto tap = [&](float tx, float ty) {
    return inside(tx, w) && inside(ty, h) ? map[static_cast<int>(ty) * w + static_cast<int>(tx)]
                                          : 0.0f;
  };
  // Each corner is weighted by the distances to the opposite sides; summed nw, ne, sw, se, with
  // every addition after the first product fused, as in the reference.
  const float nw = tap(x_west, y_north) * (to_south * to_east);
  const float with_ne = std::fma(tap(x_east, y_north), to_south * to_west, nw);
  const float with_sw = std::fma(tap(x_west, y_south), to_north * to_east, with_ne);
  return std::fma(tap(x_east, y_south), to_north * to_west, with_sw);
}

BicubicTaps bicubic_taps(const float* map, int channels, int w, int h, float gx, float gy, const float* zeros) {
  assert(map && channels > 0 && w > 0 && h > 0 && zeros);
  const float x = source_from_grid(gx, w);
  const float y = source_from_grid(gy, h);
  const float x_floor = std::floor(x), y_floor = std::floor(y);
  BicubicTaps taps;
  cubic_coefficients(x - x_floor, taps.coeff_x);
  cubic_coefficients(y - y_floor, taps.coeff_y);
  for (int i = 0; i < 4; ++i) {
    const float ty = y_floor + static_cast<float>(i - 1);
    for (int j = 0; j < 4; ++j) {
      const float tx = x_floor + static_cast<float>(j - 1);
      taps.tap[i][j] = inside(tx, w) && inside(ty, h)
                           ? map + (static_cast<size_t>(ty) * w + static_cast<size_t>(tx)) * channels
                           : zeros;
    }
  }
  return taps;
}

void bicubic_interpolate(const BicubicTaps& taps, int c_begin, int c_end, float* out) {
  for (int c = c_begin; c < c_end; ++c) {
    // Rows first (interpolate along x), then one interpolation along y, as ATen does.
    float along_x[4];
    for (int i = 0; i < 4; ++i) {
      const float v[4] = {taps.tap[i][0][c], taps.tap[i][1][c], taps.tap[i][2][c], taps.tap[i][3][c]};
      along_x[i] = interpolate_row(taps.coeff_x, v);
    }
    out[c] = interpolate_column(taps.coeff_y, along_x);
  }
}

void sample_bicubic_hwc(const float* map, int channels, int w, int h, float gx, float gy, const float* zeros,
                        float* out) {
  assert(out);
  bicubic_interpolate(bicubic_taps(map, channels, w, h, gx, gy, zeros), 0, channels, out);
}

}  // namespace xfeat
