// Sampling maps at keypoint positions exactly as XFeat's published sampler does in PyTorch:
//
//   grid = 2 * (pos / (W - 1, H - 1)) - 1           (W, H: the FULL network resolution)
//   F.grid_sample(map, grid, mode, align_corners=False, padding_mode="zeros")
//
// The (W - 1) normalisation paired with align_corners=False is off by up to half a pixel, and
// differently so for each map size; it is reproduced on purpose, because scores and descriptors
// are compared to the reference bit for bit. One consequence: a keypoint on the last column or
// row unnormalises to S - 0.5, which rounds to S and samples the zero padding.
//
// Rounding follows the golden reference build (Debian's torch 1.13, AVX2 kernels of ATen
// cpu/GridSamplerKernel.cpp). GCC contracted some of that kernel's products into fused
// multiply-adds; the std::fma calls here sit exactly where it did, found by probing the reference
// (bit-exact on 1.3M random samples of each mode). This file is built with -ffp-contract=off
// so no other product gets fused on targets that have FMA.
#pragma once

#include <cmath>

namespace xfeat {

// Pixel coordinate p (0..full_size-1) to grid coordinate in [-1, 1].
inline float grid_from_pixel(float p, int full_size) {
  return 2.0f * (p / static_cast<float>(full_size - 1)) - 1.0f;
}

// Grid coordinate to source coordinate of a map with `map_size` samples (align_corners=False):
// ((g + 1) * S - 1) / 2, evaluated as ATen does, (g + 1) * (S / 2) - 0.5 in one fused step.
inline float source_from_grid(float g, int map_size) {
  return std::fma(g + 1.0f, 0.5f * static_cast<float>(map_size), -0.5f);
}

// One channel, w x h. Round half to even, zero outside.
float sample_nearest(const float* map, int w, int h, float gx, float gy);

// One channel, w x h. Four taps, zero outside.
float sample_bilinear(const float* map, int w, int h, float gx, float gy);

// A w x h map of `channels` values per position, interleaved (HWC: map[(y * w + x) * channels +
// c]); writes one value per channel to `out`. Cubic convolution with A = -0.75 over a 4x4
// neighbourhood, taps outside the map count as zero. Interleaved, each tap is one contiguous run
// of channels (the inner loop vectorises) instead of `channels` reads a plane apart.
// `zeros`: `channels` zeros, read for the taps in the padding.
void sample_bicubic_hwc(const float* map, int channels, int w, int h, float gx, float gy, const float* zeros,
                        float* out);

// sample_bicubic_hwc in two steps, for its SIMD variants (runtime/postprocess/arm/), which share
// the first and vectorise the second: the 4x4 neighbourhood of (gx, gy), then the interpolation
// of channels [c_begin, c_end) from it (rows along x first, then one interpolation along y).
struct BicubicTaps {
  float coeff_x[4], coeff_y[4];  // weights of the taps at floor - 1 .. floor + 2
  const float* tap[4][4];        // [row][column]: the tap's channel run, `zeros` in the padding
};
BicubicTaps bicubic_taps(const float* map, int channels, int w, int h, float gx, float gy, const float* zeros);
void bicubic_interpolate(const BicubicTaps& taps, int c_begin, int c_end, float* out);

}  // namespace xfeat
