// The 3x3 convolution micro-kernel shared by f32_conv3x3s1p1__neon_8x12 and
// f32_conv3x3s2p1__neon_8x12: 8 x 12 output tiles (output channels x pixels) of one output row
// accumulated over a packed input panel. The two kernels differ only in how they pack the panel
// (stride 1: padded rows; stride 2: padded rows split into even and odd columns); the tile loop is
// the same once the three taps of a row are given as offsets. Internal to runtime/kernels/arm/;
// aarch64 only.
//
// Panel: `rows` packed input rows, `span` floats apart, one per (input channel, kernel row) in
// ascending order (ic, then ky). For a tile at segment column x, tap kx of a row is the contiguous
// floats at row + x + offset[kx], offset = {0, off1, off2}; padding is zeros in the panel, so the
// hot loop has no border test. Per row: 3 weight loads (8 floats), 9 input loads (4 floats) and 72
// fmla by lane, 86 instructions with GCC 12 (-fno-schedule-insns).
// Weights: kOutputBlocked8, already offset to the panel's first input channel; the rows of one
// block are `block_stride` floats apart in the weight array ([ic][ky][kx][8] runs contiguously).
#pragma once

#include <arm_neon.h>

#include <cassert>
#include <cstddef>

#include "runtime/kernels/arm/neon_tile.h"

namespace xfeat::kernels::neon {

constexpr int kTaps3x3 = 9;
constexpr int kMainTileCols = 12;  // NR of the main tile: 8 x 12 outputs in 24 q registers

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

// One 8-channel x 12-pixel tile (the main tile: 24 accumulators, 3 loads per 24 fmla) at panel
// column x, all columns loaded and stored (tails go through a stack tile, conv3x3_tail_tile, so
// this code has no partial-column branch). c[j] is the output of tile row j at the tile's first
// column (aliased past the valid rows).
inline void conv3x3_tile_8x12(const PanelTiles& p, const float* w_block, const float* bias, float* const c[kTileRows],
                             int x) {
  float32x4_t vacc0x0123, vacc0x4567, vacc0x89AB, vacc1x0123, vacc1x4567, vacc1x89AB, vacc2x0123, vacc2x4567;
  float32x4_t vacc2x89AB, vacc3x0123, vacc3x4567, vacc3x89AB, vacc4x0123, vacc4x4567, vacc4x89AB, vacc5x0123;
  float32x4_t vacc5x4567, vacc5x89AB, vacc6x0123, vacc6x4567, vacc6x89AB, vacc7x0123, vacc7x4567, vacc7x89AB;
  if (p.first) {
    const float32x4_t vb0123 = vld1q_f32(bias);
    const float32x4_t vb4567 = vld1q_f32(bias + 4);
    vacc0x0123 = vacc0x4567 = vacc0x89AB = vdupq_laneq_f32(vb0123, 0);
    vacc1x0123 = vacc1x4567 = vacc1x89AB = vdupq_laneq_f32(vb0123, 1);
    vacc2x0123 = vacc2x4567 = vacc2x89AB = vdupq_laneq_f32(vb0123, 2);
    vacc3x0123 = vacc3x4567 = vacc3x89AB = vdupq_laneq_f32(vb0123, 3);
    vacc4x0123 = vacc4x4567 = vacc4x89AB = vdupq_laneq_f32(vb4567, 0);
    vacc5x0123 = vacc5x4567 = vacc5x89AB = vdupq_laneq_f32(vb4567, 1);
    vacc6x0123 = vacc6x4567 = vacc6x89AB = vdupq_laneq_f32(vb4567, 2);
    vacc7x0123 = vacc7x4567 = vacc7x89AB = vdupq_laneq_f32(vb4567, 3);
  } else {  // a later chunk: continue the partial sums in out
    vacc0x0123 = vld1q_f32(c[0]), vacc0x4567 = vld1q_f32(c[0] + 4), vacc0x89AB = vld1q_f32(c[0] + 8);
    vacc1x0123 = vld1q_f32(c[1]), vacc1x4567 = vld1q_f32(c[1] + 4), vacc1x89AB = vld1q_f32(c[1] + 8);
    vacc2x0123 = vld1q_f32(c[2]), vacc2x4567 = vld1q_f32(c[2] + 4), vacc2x89AB = vld1q_f32(c[2] + 8);
    vacc3x0123 = vld1q_f32(c[3]), vacc3x4567 = vld1q_f32(c[3] + 4), vacc3x89AB = vld1q_f32(c[3] + 8);
    vacc4x0123 = vld1q_f32(c[4]), vacc4x4567 = vld1q_f32(c[4] + 4), vacc4x89AB = vld1q_f32(c[4] + 8);
    vacc5x0123 = vld1q_f32(c[5]), vacc5x4567 = vld1q_f32(c[5] + 4), vacc5x89AB = vld1q_f32(c[5] + 8);
    vacc6x0123 = vld1q_f32(c[6]), vacc6x4567 = vld1q_f32(c[6] + 4), vacc6x89AB = vld1q_f32(c[6] + 8);
    vacc7x0123 = vld1q_f32(c[7]), vacc7x4567 = vld1q_f32(c[7] + 4), vacc7x89AB = vld1q_f32(c[7] + 8);
  }

  // One tap: 8 weights (a column of the tile) times 12 pixels (a row), fmla by lane.
  auto tap = [&](const float* w, const float* in) {
    const float32x4_t va0123 = vld1q_f32(w);
    const float32x4_t va4567 = vld1q_f32(w + 4);
    const float32x4_t vx0123 = vld1q_f32(in);
    const float32x4_t vx4567 = vld1q_f32(in + 4);
    const float32x4_t vx89AB = vld1q_f32(in + 8);
    vacc0x0123 = vfmaq_laneq_f32(vacc0x0123, vx0123, va0123, 0);
    vacc0x4567 = vfmaq_laneq_f32(vacc0x4567, vx4567, va0123, 0);
    vacc0x89AB = vfmaq_laneq_f32(vacc0x89AB, vx89AB, va0123, 0);
    vacc1x0123 = vfmaq_laneq_f32(vacc1x0123, vx0123, va0123, 1);
    vacc1x4567 = vfmaq_laneq_f32(vacc1x4567, vx4567, va0123, 1);
    vacc1x89AB = vfmaq_laneq_f32(vacc1x89AB, vx89AB, va0123, 1);
    vacc2x0123 = vfmaq_laneq_f32(vacc2x0123, vx0123, va0123, 2);
    vacc2x4567 = vfmaq_laneq_f32(vacc2x4567, vx4567, va0123, 2);
    vacc2x89AB = vfmaq_laneq_f32(vacc2x89AB, vx89AB, va0123, 2);
    vacc3x0123 = vfmaq_laneq_f32(vacc3x0123, vx0123, va0123, 3);
    vacc3x4567 = vfmaq_laneq_f32(vacc3x4567, vx4567, va0123, 3);
    vacc3x89AB = vfmaq_laneq_f32(vacc3x89AB, vx89AB, va0123, 3);
    vacc4x0123 = vfmaq_laneq_f32(vacc4x0123, vx0123, va4567, 0);
    vacc4x4567 = vfmaq_laneq_f32(vacc4x4567, vx4567, va4567, 0);
    vacc4x89AB = vfmaq_laneq_f32(vacc4x89AB, vx89AB, va4567, 0);
    vacc5x0123 = vfmaq_laneq_f32(vacc5x0123, vx0123, va4567, 1);
    vacc5x4567 = vfmaq_laneq_f32(vacc5x4567, vx4567, va4567, 1);
    vacc5x89AB = vfmaq_laneq_f32(vacc5x89AB, vx89AB, va4567, 1);
    vacc6x0123 = vfmaq_laneq_f32(vacc6x0123, vx0123, va4567, 2);
    vacc6x4567 = vfmaq_laneq_f32(vacc6x4567, vx4567, va4567, 2);
    vacc6x89AB = vfmaq_laneq_f32(vacc6x89AB, vx89AB, va4567, 2);
    vacc7x0123 = vfmaq_laneq_f32(vacc7x0123, vx0123, va4567, 3);
    vacc7x4567 = vfmaq_laneq_f32(vacc7x4567, vx4567, va4567, 3);
    vacc7x89AB = vfmaq_laneq_f32(vacc7x89AB, vx89AB, va4567, 3);
  };
  // One pointer per tap column, each stepping a panel row; weights step 3 taps of a block of 8.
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
    // Made here, not before the loop, which needs all but a few of the 32 vector registers.
    const float32x4_t vmin = vdupq_n_f32(p.out_min);
    const float32x4_t vmax = vdupq_n_f32(p.out_max);
    auto clamp = [&](float32x4_t& v) { v = clamp_f32x4(v, vmin, vmax); };
    clamp(vacc0x0123), clamp(vacc0x4567), clamp(vacc0x89AB);
    clamp(vacc1x0123), clamp(vacc1x4567), clamp(vacc1x89AB);
    clamp(vacc2x0123), clamp(vacc2x4567), clamp(vacc2x89AB);
    clamp(vacc3x0123), clamp(vacc3x4567), clamp(vacc3x89AB);
    clamp(vacc4x0123), clamp(vacc4x4567), clamp(vacc4x89AB);
    clamp(vacc5x0123), clamp(vacc5x4567), clamp(vacc5x89AB);
    clamp(vacc6x0123), clamp(vacc6x4567), clamp(vacc6x89AB);
    clamp(vacc7x0123), clamp(vacc7x4567), clamp(vacc7x89AB);
  }
  // Descending rows: aliased rows past the valid ones are overwritten by the valid row.
  vst1q_f32(c[7], vacc7x0123), vst1q_f32(c[7] + 4, vacc7x4567), vst1q_f32(c[7] + 8, vacc7x89AB);
  vst1q_f32(c[6], vacc6x0123), vst1q_f32(c[6] + 4, vacc6x4567), vst1q_f32(c[6] + 8, vacc6x89AB);
  vst1q_f32(c[5], vacc5x0123), vst1q_f32(c[5] + 4, vacc5x4567), vst1q_f32(c[5] + 8, vacc5x89AB);
  vst1q_f32(c[4], vacc4x0123), vst1q_f32(c[4] + 4, vacc4x4567), vst1q_f32(c[4] + 8, vacc4x89AB);
  vst1q_f32(c[3], vacc3x0123), vst1q_f32(c[3] + 4, vacc3x4567), vst1q_f32(c[3] + 8, vacc3x89AB);
  vst1q_f32(c[2], vacc2x0123), vst1q_f32(c[2] + 4, vacc2x4567), vst1q_f32(c[2] + 8, vacc2x89AB);
  vst1q_f32(c[1], vacc1x0123), vst1q_f32(c[1] + 4, vacc1x4567), vst1q_f32(c[1] + 8, vacc1x89AB);
  vst1q_f32(c[0], vacc0x0123), vst1q_f32(c[0] + 4, vacc0x4567), vst1q_f32(c[0] + 8, vacc0x89AB);
}

// The same 8 x 8 and 8 x 4: the tail tiles of 5-8 and 1-4 columns.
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
  // One pointer per tap column, each stepping a panel row; weights step 3 taps of a block of 8.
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
    // Made here, not before the loop, which needs all but a few of the 32 vector registers.
    const float32x4_t vmin = vdupq_n_f32(p.out_min);
    const float32x4_t vmax = vdupq_n_f32(p.out_max);
    auto clamp = [&](float32x4_t& v) { v = clamp_f32x4(v, vmin, vmax); };
    clamp(vacc0x0123), clamp(vacc0x4567);
    clamp(vacc1x0123), clamp(vacc1x4567);
    clamp(vacc2x0123), clamp(vacc2x4567);
    clamp(vacc3x0123), clamp(vacc3x4567);
    clamp(vacc4x0123), clamp(vacc4x4567);
    clamp(vacc5x0123), clamp(vacc5x4567);
    clamp(vacc6x0123), clamp(vacc6x4567);
    clamp(vacc7x0123), clamp(vacc7x4567);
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

inline void conv3x3_tile_8x4(const PanelTiles& p, const float* w_block, const float* bias, float* const c[kTileRows],
                             int x) {
  float32x4_t vacc0, vacc1, vacc2, vacc3, vacc4, vacc5, vacc6, vacc7;
  if (p.first) {
    const float32x4_t vb0123 = vld1q_f32(bias);
    const float32x4_t vb4567 = vld1q_f32(bias + 4);
    vacc0 = vdupq_laneq_f32(vb0123, 0);
    vacc1 = vdupq_laneq_f32(vb0123, 1);
    vacc2 = vdupq_laneq_f32(vb0123, 2);
    vacc3 = vdupq_laneq_f32(vb0123, 3);
    vacc4 = vdupq_laneq_f32(vb4567, 0);
    vacc5 = vdupq_laneq_f32(vb4567, 1);
    vacc6 = vdupq_laneq_f32(vb4567, 2);
    vacc7 = vdupq_laneq_f32(vb4567, 3);
  } else {  // a later chunk: continue the partial sums in out
    vacc0 = vld1q_f32(c[0]);
    vacc1 = vld1q_f32(c[1]);
    vacc2 = vld1q_f32(c[2]);
    vacc3 = vld1q_f32(c[3]);
    vacc4 = vld1q_f32(c[4]);
    vacc5 = vld1q_f32(c[5]);
    vacc6 = vld1q_f32(c[6]);
    vacc7 = vld1q_f32(c[7]);
  }

  // One tap: 8 weights (a column of the tile) times 4 pixels (a row), fmla by lane.
  auto tap = [&](const float* w, const float* in) {
    const float32x4_t va0123 = vld1q_f32(w);
    const float32x4_t va4567 = vld1q_f32(w + 4);
    const float32x4_t vx0123 = vld1q_f32(in);
    vacc0 = vfmaq_laneq_f32(vacc0, vx0123, va0123, 0);
    vacc1 = vfmaq_laneq_f32(vacc1, vx0123, va0123, 1);
    vacc2 = vfmaq_laneq_f32(vacc2, vx0123, va0123, 2);
    vacc3 = vfmaq_laneq_f32(vacc3, vx0123, va0123, 3);
    vacc4 = vfmaq_laneq_f32(vacc4, vx0123, va4567, 0);
    vacc5 = vfmaq_laneq_f32(vacc5, vx0123, va4567, 1);
    vacc6 = vfmaq_laneq_f32(vacc6, vx0123, va4567, 2);
    vacc7 = vfmaq_laneq_f32(vacc7, vx0123, va4567, 3);
  };
  // One pointer per tap column, each stepping a panel row; weights step 3 taps of a block of 8.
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
    // Made here, not before the loop, which needs all but a few of the 32 vector registers.
    const float32x4_t vmin = vdupq_n_f32(p.out_min);
    const float32x4_t vmax = vdupq_n_f32(p.out_max);
    auto clamp = [&](float32x4_t& v) { v = clamp_f32x4(v, vmin, vmax); };
    clamp(vacc0);
    clamp(vacc1);
    clamp(vacc2);
    clamp(vacc3);
    clamp(vacc4);
    clamp(vacc5);
    clamp(vacc6);
    clamp(vacc7);
  }
  // Descending rows: aliased rows past the valid ones are overwritten by the valid row.
  vst1q_f32(c[7], vacc7);
  vst1q_f32(c[6], vacc6);
  vst1q_f32(c[5], vacc5);
  vst1q_f32(c[4], vacc4);
  vst1q_f32(c[3], vacc3);
  vst1q_f32(c[2], vacc2);
  vst1q_f32(c[1], vacc1);
  vst1q_f32(c[0], vacc0);
}

// 4-channel tiles for a block with at most 4 valid output channels (a layer with 4 outputs, or the
// last block when out_c % 8 is 1-4): the weights are lanes 0-3 of the block's packed groups of 8,
// and half the multiply-adds of an 8-row tile are saved.
inline void conv3x3_tile_4x12(const PanelTiles& p, const float* w_block, const float* bias, float* const c[kTileRows],
                             int x) {
  float32x4_t vacc0x0123, vacc0x4567, vacc0x89AB, vacc1x0123, vacc1x4567, vacc1x89AB, vacc2x0123, vacc2x4567;
  float32x4_t vacc2x89AB, vacc3x0123, vacc3x4567, vacc3x89AB;
  if (p.first) {
    const float32x4_t vb0123 = vld1q_f32(bias);
    vacc0x0123 = vacc0x4567 = vacc0x89AB = vdupq_laneq_f32(vb0123, 0);
    vacc1x0123 = vacc1x4567 = vacc1x89AB = vdupq_laneq_f32(vb0123, 1);
    vacc2x0123 = vacc2x4567 = vacc2x89AB = vdupq_laneq_f32(vb0123, 2);
    vacc3x0123 = vacc3x4567 = vacc3x89AB = vdupq_laneq_f32(vb0123, 3);
  } else {  // a later chunk: continue the partial sums in out
    vacc0x0123 = vld1q_f32(c[0]), vacc0x4567 = vld1q_f32(c[0] + 4), vacc0x89AB = vld1q_f32(c[0] + 8);
    vacc1x0123 = vld1q_f32(c[1]), vacc1x4567 = vld1q_f32(c[1] + 4), vacc1x89AB = vld1q_f32(c[1] + 8);
    vacc2x0123 = vld1q_f32(c[2]), vacc2x4567 = vld1q_f32(c[2] + 4), vacc2x89AB = vld1q_f32(c[2] + 8);
    vacc3x0123 = vld1q_f32(c[3]), vacc3x4567 = vld1q_f32(c[3] + 4), vacc3x89AB = vld1q_f32(c[3] + 8);
  }

  // One tap: 4 weights (a column of the tile) times 12 pixels (a row), fmla by lane.
  auto tap = [&](const float* w, const float* in) {
    const float32x4_t va0123 = vld1q_f32(w);
    const float32x4_t vx0123 = vld1q_f32(in);
    const float32x4_t vx4567 = vld1q_f32(in + 4);
    const float32x4_t vx89AB = vld1q_f32(in + 8);
    vacc0x0123 = vfmaq_laneq_f32(vacc0x0123, vx0123, va0123, 0);
    vacc0x4567 = vfmaq_laneq_f32(vacc0x4567, vx4567, va0123, 0);
    vacc0x89AB = vfmaq_laneq_f32(vacc0x89AB, vx89AB, va0123, 0);
    vacc1x0123 = vfmaq_laneq_f32(vacc1x0123, vx0123, va0123, 1);
    vacc1x4567 = vfmaq_laneq_f32(vacc1x4567, vx4567, va0123, 1);
    vacc1x89AB = vfmaq_laneq_f32(vacc1x89AB, vx89AB, va0123, 1);
    vacc2x0123 = vfmaq_laneq_f32(vacc2x0123, vx0123, va0123, 2);
    vacc2x4567 = vfmaq_laneq_f32(vacc2x4567, vx4567, va0123, 2);
    vacc2x89AB = vfmaq_laneq_f32(vacc2x89AB, vx89AB, va0123, 2);
    vacc3x0123 = vfmaq_laneq_f32(vacc3x0123, vx0123, va0123, 3);
    vacc3x4567 = vfmaq_laneq_f32(vacc3x4567, vx4567, va0123, 3);
    vacc3x89AB = vfmaq_laneq_f32(vacc3x89AB, vx89AB, va0123, 3);
  };
  // One pointer per tap column, each stepping a panel row; weights step 3 taps of a block of 8.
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
    // Made here, not before the loop, which needs all but a few of the 32 vector registers.
    const float32x4_t vmin = vdupq_n_f32(p.out_min);
    const float32x4_t vmax = vdupq_n_f32(p.out_max);
    auto clamp = [&](float32x4_t& v) { v = clamp_f32x4(v, vmin, vmax); };
    clamp(vacc0x0123), clamp(vacc0x4567), clamp(vacc0x89AB);
    clamp(vacc1x0123), clamp(vacc1x4567), clamp(vacc1x89AB);
    clamp(vacc2x0123), clamp(vacc2x4567), clamp(vacc2x89AB);
    clamp(vacc3x0123), clamp(vacc3x4567), clamp(vacc3x89AB);
  }
  // Descending rows: aliased rows past the valid ones are overwritten by the valid row.
  vst1q_f32(c[3], vacc3x0123), vst1q_f32(c[3] + 4, vacc3x4567), vst1q_f32(c[3] + 8, vacc3x89AB);
  vst1q_f32(c[2], vacc2x0123), vst1q_f32(c[2] + 4, vacc2x4567), vst1q_f32(c[2] + 8, vacc2x89AB);
  vst1q_f32(c[1], vacc1x0123), vst1q_f32(c[1] + 4, vacc1x4567), vst1q_f32(c[1] + 8, vacc1x89AB);
  vst1q_f32(c[0], vacc0x0123), vst1q_f32(c[0] + 4, vacc0x4567), vst1q_f32(c[0] + 8, vacc0x89AB);
}

inline void conv3x3_tile_4x8(const PanelTiles& p, const float* w_block, const float* bias, float* const c[kTileRows],
                             int x) {
  float32x4_t vacc0x0123, vacc0x4567, vacc1x0123, vacc1x4567, vacc2x0123, vacc2x4567, vacc3x0123, vacc3x4567;
  if (p.first) {
    const float32x4_t vb0123 = vld1q_f32(bias);
    vacc0x0123 = vacc0x4567 = vdupq_laneq_f32(vb0123, 0);
    vacc1x0123 = vacc1x4567 = vdupq_laneq_f32(vb0123, 1);
    vacc2x0123 = vacc2x4567 = vdupq_laneq_f32(vb0123, 2);
    vacc3x0123 = vacc3x4567 = vdupq_laneq_f32(vb0123, 3);
  } else {  // a later chunk: continue the partial sums in out
    vacc0x0123 = vld1q_f32(c[0]), vacc0x4567 = vld1q_f32(c[0] + 4);
    vacc1x0123 = vld1q_f32(c[1]), vacc1x4567 = vld1q_f32(c[1] + 4);
    vacc2x0123 = vld1q_f32(c[2]), vacc2x4567 = vld1q_f32(c[2] + 4);
    vacc3x0123 = vld1q_f32(c[3]), vacc3x4567 = vld1q_f32(c[3] + 4);
  }

  // One tap: 4 weights (a column of the tile) times 8 pixels (a row), fmla by lane.
  auto tap = [&](const float* w, const float* in) {
    const float32x4_t va0123 = vld1q_f32(w);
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
  };
  // One pointer per tap column, each stepping a panel row; weights step 3 taps of a block of 8.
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
    // Made here, not before the loop, which needs all but a few of the 32 vector registers.
    const float32x4_t vmin = vdupq_n_f32(p.out_min);
    const float32x4_t vmax = vdupq_n_f32(p.out_max);
    auto clamp = [&](float32x4_t& v) { v = clamp_f32x4(v, vmin, vmax); };
    clamp(vacc0x0123), clamp(vacc0x4567);
    clamp(vacc1x0123), clamp(vacc1x4567);
    clamp(vacc2x0123), clamp(vacc2x4567);
    clamp(vacc3x0123), clamp(vacc3x4567);
  }
  // Descending rows: aliased rows past the valid ones are overwritten by the valid row.
  vst1q_f32(c[3], vacc3x0123), vst1q_f32(c[3] + 4, vacc3x4567);
  vst1q_f32(c[2], vacc2x0123), vst1q_f32(c[2] + 4, vacc2x4567);
  vst1q_f32(c[1], vacc1x0123), vst1q_f32(c[1] + 4, vacc1x4567);
  vst1q_f32(c[0], vacc0x0123), vst1q_f32(c[0] + 4, vacc0x4567);
}

inline void conv3x3_tile_4x4(const PanelTiles& p, const float* w_block, const float* bias, float* const c[kTileRows],
                             int x) {
  float32x4_t vacc0, vacc1, vacc2, vacc3;
  if (p.first) {
    const float32x4_t vb0123 = vld1q_f32(bias);
    vacc0 = vdupq_laneq_f32(vb0123, 0);
    vacc1 = vdupq_laneq_f32(vb0123, 1);
    vacc2 = vdupq_laneq_f32(vb0123, 2);
    vacc3 = vdupq_laneq_f32(vb0123, 3);
  } else {  // a later chunk: continue the partial sums in out
    vacc0 = vld1q_f32(c[0]);
    vacc1 = vld1q_f32(c[1]);
    vacc2 = vld1q_f32(c[2]);
    vacc3 = vld1q_f32(c[3]);
  }

  // One tap: 4 weights (a column of the tile) times 4 pixels (a row), fmla by lane.
  auto tap = [&](const float* w, const float* in) {
    const float32x4_t va0123 = vld1q_f32(w);
    const float32x4_t vx0123 = vld1q_f32(in);
    vacc0 = vfmaq_laneq_f32(vacc0, vx0123, va0123, 0);
    vacc1 = vfmaq_laneq_f32(vacc1, vx0123, va0123, 1);
    vacc2 = vfmaq_laneq_f32(vacc2, vx0123, va0123, 2);
    vacc3 = vfmaq_laneq_f32(vacc3, vx0123, va0123, 3);
  };
  // One pointer per tap column, each stepping a panel row; weights step 3 taps of a block of 8.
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
    // Made here, not before the loop, which needs all but a few of the 32 vector registers.
    const float32x4_t vmin = vdupq_n_f32(p.out_min);
    const float32x4_t vmax = vdupq_n_f32(p.out_max);
    auto clamp = [&](float32x4_t& v) { v = clamp_f32x4(v, vmin, vmax); };
    clamp(vacc0);
    clamp(vacc1);
    clamp(vacc2);
    clamp(vacc3);
  }
  // Descending rows: aliased rows past the valid ones are overwritten by the valid row.
  vst1q_f32(c[3], vacc3);
  vst1q_f32(c[2], vacc2);
  vst1q_f32(c[1], vacc1);
  vst1q_f32(c[0], vacc0);
}

// A last tile of n columns narrower than the tile kernel's `width` (`rows` = its 8 or 4 rows): the
// kernel runs on a stack tile (the partial sums copied in first for a later chunk) and n columns
// are copied out, rows in descending order (aliasing, see tile_row_ptr).
template <typename TileKernel>
inline void conv3x3_tail_tile(const PanelTiles& p, const float* w_block, const float* bias, float* const c[kTileRows],
                              int x, int n, int width, int rows, TileKernel kernel) {
  assert(n > 0 && n < width && width <= kMainTileCols);
  (void)width;
  alignas(16) float tile[kTileRows][kMainTileCols] = {};
  float* const t[kTileRows] = {tile[0], tile[1], tile[2], tile[3], tile[4], tile[5], tile[6], tile[7]};
  if (!p.first) {
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < n; ++i) tile[j][i] = c[j][x + i];
  }
  kernel(p, w_block, bias, t, x);
  for (int j = rows - 1; j >= 0; --j)
    for (int i = 0; i < n; ++i) c[j][x + i] = tile[j][i];
}

// Width of the tile that computes the last `tail` (0..11) columns of a segment: 0, 4, 8 or 12.
constexpr int tail_tile_cols(int tail) { return tail == 0 ? 0 : tail <= 4 ? 4 : tail <= 8 ? 8 : kMainTileCols; }

// Output columns the tiles of a `cols`-column segment compute (a panel row must cover these plus
// the taps' reach): full 12-column tiles and the tail tile.
constexpr int panel_tile_cols(int cols) {
  return cols / kMainTileCols * kMainTileCols + tail_tile_cols(cols % kMainTileCols);
}

// One block's tiles of a segment: `rows`-row main tiles of 12 columns, then the tail (see
// conv3x3_panel_tiles). `at(x)` gives the block's output rows at column x.
template <int rows, typename At, typename Main, typename Tile8, typename Tile4>
inline void conv3x3_block_tiles(const PanelTiles& p, const float* w_block, const float* bias,
                                float* const c[kTileRows], At at, int full_cols, int tail, Main tile12, Tile8 tile8,
                                Tile4 tile4) {
  for (int x = 0; x < full_cols; x += kMainTileCols) tile12(p, w_block, bias, at(x), x);
  switch (tail_tile_cols(tail)) {
    case 0:
      break;
    case 4:
      if (tail == 4) {
        tile4(p, w_block, bias, at(full_cols), full_cols);
      } else {
        conv3x3_tail_tile(p, w_block, bias, c, full_cols, tail, 4, rows, tile4);
      }
      break;
    case 8:
      if (tail == 8) {
        tile8(p, w_block, bias, at(full_cols), full_cols);
      } else {
        conv3x3_tail_tile(p, w_block, bias, c, full_cols, tail, 8, rows, tile8);
      }
      break;
    default:
      conv3x3_tail_tile(p, w_block, bias, c, full_cols, tail, kMainTileCols, rows, tile12);
      break;
  }
}

// All tiles of the segment, every output channel block: 8x12 tiles (4x12 for a block of at most 4
// valid channels), then the last 1-11 columns as one tile 4, 8 or 12 wide, through a stack tile
// unless the tail is exactly 4 or 8 columns. A tail tile computes panel zeros past the segment's
// columns, which are not stored.
inline void conv3x3_panel_tiles(const PanelTiles& p) {
  assert(p.rows > 0 && p.cols > 0 && p.out_c > 0);
  const int blocks = (p.out_c + kTileRows - 1) / kTileRows;
  const int full_cols = p.cols / kMainTileCols * kMainTileCols;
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
    if (valid > 4) {
      auto t12 = [](auto&&... a) { conv3x3_tile_8x12(a...); };
      auto t8 = [](auto&&... a) { conv3x3_tile_8x8(a...); };
      auto t4 = [](auto&&... a) { conv3x3_tile_8x4(a...); };
      conv3x3_block_tiles<kTileRows>(p, w_block, bias, c, at, full_cols, tail, t12, t8, t4);
    } else {
      auto t12 = [](auto&&... a) { conv3x3_tile_4x12(a...); };
      auto t8 = [](auto&&... a) { conv3x3_tile_4x8(a...); };
      auto t4 = [](auto&&... a) { conv3x3_tile_4x4(a...); };
      conv3x3_block_tiles<4>(p, w_block, bias, c, at, full_cols, tail, t12, t8, t4);
    }
  }
}

}  // namespace xfeat::kernels::neon
