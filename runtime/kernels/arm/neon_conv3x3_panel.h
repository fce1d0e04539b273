// The 3x3 convolution micro-kernel shared by f32_conv3x3s1p1__neon_8x8 and
// f32_conv3x3s2p1__neon_8x8: 8x8 output tiles of one output row accumulated over a packed input
// panel. The two kernels differ only in how they pack the panel (stride 1: padded rows; stride 2:
// padded rows split into even and odd columns); the tile loop is the same once the three taps of a
// row are given as offsets. Internal to runtime/kernels/arm/; aarch64 only.
//
// Panel: `rows` packed input rows, `span` floats apart, one per (input channel, kernel row) in
// ascending order (ic, then ky). For tile t (output columns t*8 .. t*8+7 of the segment), tap kx
// of a row is the 8 contiguous floats at row + t*8 + offset[kx], offset = {0, off1, off2}; padding
// is zeros in the panel, so the hot loop has no border test.
// Weights: kOutputBlocked8, already offset to the panel's first input channel; the rows of one
// block are `block_stride` floats apart in the weight array ([ic][ky][kx][8] runs contiguously).
#pragma once

#include <arm_neon.h>

#include <cassert>
#include <cstddef>

#include "runtime/kernels/arm/neon_tile_8x8.h"

namespace xfeat::kernels::neon {

constexpr int kTaps3x3 = 9;

struct PanelTiles {
  const float* panel;
  size_t span;            // floats between panel rows
  ptrdiff_t off1, off2;   // offsets of taps kx = 1, 2 (kx = 0 is at 0)
  int rows;               // panel rows: input channels of the chunk x 3
  const float* weights;   // packed, at block 0 and the chunk's first input channel
  size_t block_stride;    // floats between weight blocks: in_c * 9 * 8
  const float* bias;      // packed bias (read only when `first`)
  int out_c;
  float* out;             // output channel 0 at this output row and the segment's first column
  size_t plane;           // floats between output channels
  int cols;               // output columns of the segment
  bool first, last;       // first chunk: start from the bias; last chunk: clamp
  float out_min, out_max;
};

// One 8-channel x 8-pixel tile at panel column x, all 8 columns loaded and stored (tails go
// through a stack tile, conv3x3_tail_tile, so this code has no partial-column branch). c[j] is the
// output of tile row j at the tile's first column (aliased past the valid rows).
inline void conv3x3_tile_8x8(const PanelTiles& p, const float* w_block, const float* bias, float* const c[kTileRows],
                             int x) {
  float32x4_t vacc0x0123, vacc0x4567, vacc1x0123, vacc1x4567, vacc2x0123, vacc2x4567, vacc3x0123, vacc3x4567;
  float32x4_t vacc4x0123, vacc4x4567, vacc5x0123, vacc5x4567, vacc6x0123, vacc6x4567, vacc7x0123, vacc7x4567;
  if (p.first) {
    const float32x4_t vb0123 = vld1q_f32(bias);
    const float32x4_t vb4567 = vld1q_f32(bias + 4);
    vacc0x0123 = vacc0x4567 = vdupq_laneq_f32(vb0123, 0);
    vacc1x0123 = vacc1x4567 = vdupq_laneq_f32(vb0123, 1);
    vacc2x0123 = vacc2x4567 = vdupq_laneq_f32(vb0123, 2);
    vacc3x0123 = vacc3x4567 = vdupq_laneq_f32(vb0123, 3);
    vacc4x0123 = vacc4x4567 = vdupq_laneq_f32(vb4567, 0);
    vacc5x0123 = vacc5x4567 = vdupq_laneq_f32(vb4567, 1);
    vacc6x0123 = vacc6x4567 = vdupq_laneq_f32(vb4567, 2);
    vacc7x0123 = vacc7x4567 = vdupq_laneq_f32(vb4567, 3);
  } else {  // a later chunk: continue the partial sums in out
    vacc0x0123 = vld1q_f32(c[0]), vacc0x4567 = vld1q_f32(c[0] + 4);
    vacc1x0123 = vld1q_f32(c[1]), vacc1x4567 = vld1q_f32(c[1] + 4);
    vacc2x0123 = vld1q_f32(c[2]), vacc2x4567 = vld1q_f32(c[2] + 4);
    vacc3x0123 = vld1q_f32(c[3]), vacc3x4567 = vld1q_f32(c[3] + 4);
    vacc4x0123 = vld1q_f32(c[4]), vacc4x4567 = vld1q_f32(c[4] + 4);
    vacc5x0123 = vld1q_f32(c[5]), vacc5x4567 = vld1q_f32(c[5] + 4);
    vacc6x0123 = vld1q_f32(c[6]), vacc6x4567 = vld1q_f32(c[6] + 4);
    vacc7x0123 = vld1q_f32(c[7]), vacc7x4567 = vld1q_f32(c[7] + 4);
  }

  // One tap: 8 weights (a column of the tile) times 8 pixels (a row), fmla by lane.
  auto tap = [&](const float* w, const float* in) {
    const float32x4_t va0123 = vld1q_f32(w);
    const float32x4_t va4567 = vld1q_f32(w + 4);
    const float32x4_t vx0123 = vld1q_f32(in);
    const float32x4_t vx4567 = vld1q_f32(in + 4);
    vacc0x0123 = vfmaq_laneq_f32(vacc0x0123, vx0123, va0123, 0);
    vacc0x4567 = vfmaq_laneq_f32(vacc0x4567, vx4567, va0123, 0);
    vacc1x0123 = vfmaq_laneq_f32(vacc1x0123, vx0123, va0123, 1);
    vacc1x4567 = vfmaq_laneq_f32(vacc1x4567, vx4567, va0123, 1);
    vacc2x0123 = vfmaq_laneq_f32(vacc2x0123, vx0123, va0123, 2);
    vacc2x4567 = vfmaq_laneq_f32(vacc2x4567, vx4567, va0123, 2);
    vacc3x0123 = vfmaq_laneq_f32(vacc3x0123, vx0123, va0123, 3);
    vacc3x4567 = vfmaq_laneq_f32(vacc3x4567, vx4567, va0123, 3);
    vacc4x0123 = vfmaq_laneq_f32(vacc4x0123, vx0123, va4567, 0);
    vacc4x4567 = vfmaq_laneq_f32(vacc4x4567, vx4567, va4567, 0);
    vacc5x0123 = vfmaq_laneq_f32(vacc5x0123, vx0123, va4567, 1);
    vacc5x4567 = vfmaq_laneq_f32(vacc5x4567, vx4567, va4567, 1);
    vacc6x0123 = vfmaq_laneq_f32(vacc6x0123, vx0123, va4567, 2);
    vacc6x4567 = vfmaq_laneq_f32(vacc6x4567, vx4567, va4567, 2);
    vacc7x0123 = vfmaq_laneq_f32(vacc7x0123, vx0123, va4567, 3);
    vacc7x4567 = vfmaq_laneq_f32(vacc7x4567, vx4567, va4567, 3);
  };
  // One pointer per tap column, each stepping a panel row.
  const float* x0 = p.panel + x;
  const float* x1 = x0 + p.off1;
  const float* x2 = x0 + p.off2;
  const float* w = w_block;
  const size_t span = p.span;
  for (int r = p.rows; r != 0; --r) {
    tap(w, x0);
    tap(w + kTileRows, x1);
    tap(w + 2 * kTileRows, x2);
    w += 3 * kTileRows;
    x0 += span;
    x1 += span;
    x2 += span;
  }

  if (p.last) {
    // Made here, not before the loop, which needs 28 of the 32 vector registers.
    const float32x4_t vmin = vdupq_n_f32(p.out_min);
    const float32x4_t vmax = vdupq_n_f32(p.out_max);
    auto clamp = [&](float32x4_t v) { return clamp_f32x4(v, vmin, vmax); };
    vacc0x0123 = clamp(vacc0x0123), vacc0x4567 = clamp(vacc0x4567);
    vacc1x0123 = clamp(vacc1x0123), vacc1x4567 = clamp(vacc1x4567);
    vacc2x0123 = clamp(vacc2x0123), vacc2x4567 = clamp(vacc2x4567);
    vacc3x0123 = clamp(vacc3x0123), vacc3x4567 = clamp(vacc3x4567);
    vacc4x0123 = clamp(vacc4x0123), vacc4x4567 = clamp(vacc4x4567);
    vacc5x0123 = clamp(vacc5x0123), vacc5x4567 = clamp(vacc5x4567);
    vacc6x0123 = clamp(vacc6x0123), vacc6x4567 = clamp(vacc6x4567);
    vacc7x0123 = clamp(vacc7x0123), vacc7x4567 = clamp(vacc7x4567);
  }
  // Descending rows: aliased rows past the valid ones are overwritten by the valid row.
  vst1q_f32(c[7], vacc7x0123), vst1q_f32(c[7] + 4, vacc7x4567);
  vst1q_f32(c[6], vacc6x0123), vst1q_f32(c[6] + 4, vacc6x4567);
  vst1q_f32(c[5], vacc5x0123), vst1q_f32(c[5] + 4, vacc5x4567);
  vst1q_f32(c[4], vacc4x0123), vst1q_f32(c[4] + 4, vacc4x4567);
  vst1q_f32(c[3], vacc3x0123), vst1q_f32(c[3] + 4, vacc3x4567);
  vst1q_f32(c[2], vacc2x0123), vst1q_f32(c[2] + 4, vacc2x4567);
  vst1q_f32(c[1], vacc1x0123), vst1q_f32(c[1] + 4, vacc1x4567);
  vst1q_f32(c[0], vacc0x0123), vst1q_f32(c[0] + 4, vacc0x4567);
}

// The same for a last tile of at most 4 columns: 8 channels x 4 pixels, half the multiply-adds.
inline void conv3x3_tile_8x4(const PanelTiles& p, const float* w_block, const float* bias, float* const c[kTileRows],
                             int x) {
  float32x4_t vacc0, vacc1, vacc2, vacc3, vacc4, vacc5, vacc6, vacc7;
  if (p.first) {
    const float32x4_t vb0123 = vld1q_f32(bias);
    const float32x4_t vb4567 = vld1q_f32(bias + 4);
    vacc0 = vdupq_laneq_f32(vb0123, 0), vacc1 = vdupq_laneq_f32(vb0123, 1);
    vacc2 = vdupq_laneq_f32(vb0123, 2), vacc3 = vdupq_laneq_f32(vb0123, 3);
    vacc4 = vdupq_laneq_f32(vb4567, 0), vacc5 = vdupq_laneq_f32(vb4567, 1);
    vacc6 = vdupq_laneq_f32(vb4567, 2), vacc7 = vdupq_laneq_f32(vb4567, 3);
  } else {
    vacc0 = vld1q_f32(c[0]), vacc1 = vld1q_f32(c[1]), vacc2 = vld1q_f32(c[2]);
    vacc3 = vld1q_f32(c[3]), vacc4 = vld1q_f32(c[4]), vacc5 = vld1q_f32(c[5]);
    vacc6 = vld1q_f32(c[6]), vacc7 = vld1q_f32(c[7]);
  }
  auto tap = [&](const float* w, const float* in) {
    const float32x4_t va0123 = vld1q_f32(w);
    const float32x4_t va4567 = vld1q_f32(w + 4);
    const float32x4_t vx = vld1q_f32(in);
    vacc0 = vfmaq_laneq_f32(vacc0, vx, va0123, 0);
    vacc1 = vfmaq_laneq_f32(vacc1, vx, va0123, 1);
    vacc2 = vfmaq_laneq_f32(vacc2, vx, va0123, 2);
    vacc3 = vfmaq_laneq_f32(vacc3, vx, va0123, 3);
    vacc4 = vfmaq_laneq_f32(vacc4, vx, va4567, 0);
    vacc5 = vfmaq_laneq_f32(vacc5, vx, va4567, 1);
    vacc6 = vfmaq_laneq_f32(vacc6, vx, va4567, 2);
    vacc7 = vfmaq_laneq_f32(vacc7, vx, va4567, 3);
  };
  const float* x0 = p.panel + x;
  const float* x1 = x0 + p.off1;
  const float* x2 = x0 + p.off2;
  const float* w = w_block;
  const size_t span = p.span;
  for (int r = p.rows; r != 0; --r) {
    tap(w, x0);
    tap(w + kTileRows, x1);
    tap(w + 2 * kTileRows, x2);
    w += 3 * kTileRows;
    x0 += span;
    x1 += span;
    x2 += span;
  }
  if (p.last) {
    const float32x4_t vmin = vdupq_n_f32(p.out_min);
    const float32x4_t vmax = vdupq_n_f32(p.out_max);
    auto clamp = [&](float32x4_t v) { return clamp_f32x4(v, vmin, vmax); };
    vacc0 = clamp(vacc0), vacc1 = clamp(vacc1), vacc2 = clamp(vacc2), vacc3 = clamp(vacc3);
    vacc4 = clamp(vacc4), vacc5 = clamp(vacc5), vacc6 = clamp(vacc6), vacc7 = clamp(vacc7);
  }
  vst1q_f32(c[7], vacc7), vst1q_f32(c[6], vacc6), vst1q_f32(c[5], vacc5);
  vst1q_f32(c[4], vacc4), vst1q_f32(c[3], vacc3), vst1q_f32(c[2], vacc2);
  vst1q_f32(c[1], vacc1), vst1q_f32(c[0], vacc0);
}

// A last tile of n columns narrower than the tile kernel's `width`: the kernel runs on a stack
// tile (the partial sums copied in first for a later chunk) and n columns are copied out, rows in
// descending order (aliasing, see tile_row_ptr).
template <typename TileKernel>
inline void conv3x3_tail_tile(const PanelTiles& p, const float* w_block, const float* bias, float* const c[kTileRows],
                              int x, int n, int width, TileKernel kernel) {
  assert(n > 0 && n < width && width <= kTileCols);
  (void)width;
  alignas(16) float tile[kTileRows][kTileCols] = {};
  float* const t[kTileRows] = {tile[0], tile[1], tile[2], tile[3], tile[4], tile[5], tile[6], tile[7]};
  if (!p.first) {
    for (int j = 0; j < kTileRows; ++j)
      for (int i = 0; i < n; ++i) tile[j][i] = c[j][x + i];
  }
  kernel(p, w_block, bias, t, x);
  for (int j = kTileRows - 1; j >= 0; --j)
    for (int i = 0; i < n; ++i) c[j][x + i] = tile[j][i];
}

// All tiles of the segment, every output channel block: full 8-column tiles, then the last
// columns as one 8x8 (5-7 columns) or 8x4 (1-4 columns) tile. A tail tile computes panel zeros
// past the segment's columns, which are not stored.
inline void conv3x3_panel_tiles_8x8(const PanelTiles& p) {
  assert(p.rows > 0 && p.cols > 0 && p.out_c > 0);
  const int blocks = (p.out_c + kTileRows - 1) / kTileRows;
  const int full_cols = p.cols / kTileCols * kTileCols;
  const int tail = p.cols - full_cols;
  for (int ob = 0; ob < blocks; ++ob) {
    const int valid = p.out_c - ob * kTileRows < kTileRows ? p.out_c - ob * kTileRows : kTileRows;
    const float* w_block = p.weights + static_cast<size_t>(ob) * p.block_stride;
    const float* bias = p.bias + ob * kTileRows;
    float* out_block = p.out + static_cast<size_t>(ob) * kTileRows * p.plane;
    float* c[kTileRows];
    for (int j = 0; j < kTileRows; ++j) c[j] = tile_row_ptr(out_block, p.plane, j, valid);
    float* ct[kTileRows];
    auto at = [&](int x) {
      for (int j = 0; j < kTileRows; ++j) ct[j] = c[j] + x;
      return ct;
    };
    for (int x = 0; x < full_cols; x += kTileCols) conv3x3_tile_8x8(p, w_block, bias, at(x), x);
    if (tail > 4) {
      conv3x3_tail_tile(p, w_block, bias, c, full_cols, tail, kTileCols, [](auto&&... a) { conv3x3_tile_8x8(a...); });
    } else if (tail == 4) {
      conv3x3_tile_8x4(p, w_block, bias, at(full_cols), full_cols);
    } else if (tail > 0) {
      conv3x3_tail_tile(p, w_block, bias, c, full_cols, tail, 4, [](auto&&... a) { conv3x3_tile_8x4(a...); });
    }
  }
}

}  // namespace xfeat::kernels::neon
