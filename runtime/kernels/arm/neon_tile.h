// What the register tiles of the NEON convolution kernels (f32_conv*__neon_8x12.cc) share: 8
// output channels per tile (rows, one per packed weight lane: WeightLayout::kOutputBlocked8) in
// accumulators vacc<row>x0123 / x4567 / x89AB (columns), the aliasing of rows past out_c, and the
// fused clamp. Internal to runtime/kernels/arm/; aarch64 only.
#pragma once

#include <arm_neon.h>

#include <cstddef>

namespace xfeat::kernels::neon {

constexpr int kTileRows = 8;  // MR: output channels per tile = WeightLayout::kOutputBlocked8's block
constexpr int kTileCols = 8;  // pixels of the 8x8 tail tiles (the main tiles are 12 wide)

// Output row pointer of tile row j when only `valid` (1..8) rows of the block exist: rows past the
// last valid one alias it (XNNPACK's c1 = c0), so the store sequence has no branch per row. Their
// values differ from the valid row's (zero weights), so tiles store rows in descending order and
// the valid row's value is written last.
inline float* tile_row_ptr(float* block_out, size_t row_stride, int j, int valid) {
  return block_out + static_cast<size_t>(j < valid ? j : valid - 1) * row_stride;
}

// clamp(v, vmin, vmax) lane-wise: the fused activation ({0, inf} is ReLU).
inline float32x4_t clamp_f32x4(float32x4_t v, float32x4_t vmin, float32x4_t vmax) {
  return vminq_f32(vmaxq_f32(v, vmin), vmax);
}

}  // namespace xfeat::kernels::neon
