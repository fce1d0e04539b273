// The 3x3 convolution shared by f32_conv3x3s1p1__neon_8x12 and f32_conv3x3s2p1__neon_8x12:
// the driver (conv3x3p1_panels: output rows, column segments, input-channel chunks packed into a
// stack panel) and the MR x NR output tiles (output channels x pixels) of one output row
// accumulated over that panel. The two kernels differ only in how they pack the panel (stride 1:
// padded rows; stride 2: padded rows split into even and odd columns), which each supplies as a
// Packing; the tile loop is the same once the three taps of a row are given as offsets. Internal
// to runtime/kernels/arm/; aarch64 only.
//
// Panel: `rows` packed input rows, `span` floats apart, one per (input channel, kernel row) in
// ascending order (ic, then ky). For a tile at segment column x, tap kx of a row is the contiguous
// floats at row + x + offset[kx], offset = {0, off1, off2}; padding is zeros in the panel, so the
// hot loop has no border test. Per row: 3 weight loads (8 floats), 3 input loads (12 floats) and 72
// fmla by lane, 84 instructions in the 8x12 tile (tile_8xn).
// Weights: kOutputBlocked8, already offset to the panel's first input channel; the rows of one
// block are `block_stride` floats apart in the weight array ([ic][ky][kx][8] runs contiguously).
#pragma once

#include <arm_neon.h>

#include <algorithm>
#include <cassert>
#include <climits>
#include <cstddef>

#include "runtime/kernels/arm/neon_tile.h"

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

// One 4 x NR tile of a block of at most 4 valid output channels (the weights are lanes 0-3 of the
// block's packed groups of 8, and half the multiply-adds are saved; NR = 12, or 8 and 4 for the
// tails) at panel column x, all columns loaded and stored (tails narrower than NR go through a stack tile,
// conv3x3_tail_tile, so this code has no partial-column branch). c[j] is the output of tile row j
// at the tile's first column (aliased past the valid rows). Called through conv3x3_tile.
template <int NR>
inline void conv3x3_tile_4rows(const PanelTiles& p, const float* w_block, const float* bias,
                               float* const c[kTileRows], int x) {
  Tile<4, NR> t;
  if (p.first) {
    t.set_bias(bias);
  } else {  // a later chunk: continue the partial sums in out
    t.load(c, 0);
  }
  // One pointer per tap column, each stepping a panel row; weights step 3 taps of a block of 8.
  const float* x0 = p.panel + x;
  const float* x1 = x0 + p.off1;
  const float* x2 = x0 + p.off2;
  const float* w = w_block;
  const size_t span = p.span;
  for (int r = p.rows; r != 0; --r) {
    t.fma(w, x0);
    t.fma(w + kTileRows, x1);
    t.fma(w + 2 * kTileRows, x2);
    w += 3 * kTileRows;
    x0 += span;
    x1 += span;
    x2 += span;
  }
  if (p.last) t.clamp(p.out_min, p.out_max);
  t.store(c, 0);
}

// The 8-row tiles (tile_8xn, neon_tile.h: inline asm, a panel row's 3 taps per step triple), never
// inlined: inlined into the block loop, GCC's 8x12 tile loop got 4 vector moves.
template <int NR>
__attribute__((noinline)) void conv3x3_tile_8rows(const PanelTiles& p, const float* w_block, const float* bias,
                                                  float* const c[kTileRows], int x) {
  const float* x0 = p.panel + x;
  tile_8xn<NR>(MainTileSteps{w_block, {x0, x0 + p.off1, x0 + p.off2}, p.span, static_cast<size_t>(p.rows), 0, 0},
               p.first ? bias : nullptr, c, 0, p.last, p.out_min, p.out_max);
}

// The MR x NR tile: 8-row tiles out of line, 4-row ones left to GCC, which inlines them (GCC 12
// inlines every 4-row tile: their loops need few registers and lose nothing there). block1.0's 4
// output channels run 4x12 tiles over the whole frame, where calling them costs ~26 instructions
// per tile, 0.37M (0.13%) per extraction.
template <int MR, int NR>
inline void conv3x3_tile(const PanelTiles& p, const float* w_block, const float* bias, float* const c[kTileRows],
                         int x) {
  if constexpr (MR == kTileRows) {
    conv3x3_tile_8rows<NR>(p, w_block, bias, c, x);
  } else {
    conv3x3_tile_4rows<NR>(p, w_block, bias, c, x);
  }
}

// A last tile of n columns narrower than NR: the MR x NR tile runs on a stack tile (the partial
// sums copied in first for a later chunk) and n columns are copied out, rows in descending order
// (aliasing, see tile_row_ptr).
template <int MR, int NR>
inline void conv3x3_tail_tile(const PanelTiles& p, const float* w_block, const float* bias, float* const c[kTileRows],
                              int x, int n) {
  static_assert(NR <= kMainTileCols, "the stack tile holds the main tile");
  assert(n > 0 && n < NR);
  alignas(16) float tile[kTileRows][kMainTileCols] = {};
  float* const t[kTileRows] = {tile[0], tile[1], tile[2], tile[3], tile[4], tile[5], tile[6], tile[7]};
  if (!p.first) {
    for (int j = 0; j < MR; ++j)
      for (int i = 0; i < n; ++i) tile[j][i] = c[j][x + i];
  }
  conv3x3_tile<MR, NR>(p, w_block, bias, t, x);
  for (int j = MR - 1; j >= 0; --j)
    for (int i = 0; i < n; ++i) c[j][x + i] = tile[j][i];
}

// Width of the tile that computes the last `tail` (0..11) columns of a segment: 0, 4, 8 or 12.
constexpr int tail_tile_cols(int tail) { return tail == 0 ? 0 : tail <= 4 ? 4 : tail <= 8 ? 8 : kMainTileCols; }

// Output columns the tiles of a `cols`-column segment compute (a panel row must cover these plus
// the taps' reach): full 12-column tiles and the tail tile.
constexpr int panel_tile_cols(int cols) {
  return cols / kMainTileCols * kMainTileCols + tail_tile_cols(cols % kMainTileCols);
}

// The last `tail` (1..11) columns of a block at column x as one MR x NR tile, NR >= tail: in place
// when exactly NR, else through the stack tile. `at(x)` gives the block's output rows at column x.
template <int MR, int NR, typename At>
inline void conv3x3_last_tile(const PanelTiles& p, const float* w_block, const float* bias, float* const c[kTileRows],
                              At at, int x, int tail) {
  if (tail == NR) {
    conv3x3_tile<MR, NR>(p, w_block, bias, at(x), x);
  } else {
    conv3x3_tail_tile<MR, NR>(p, w_block, bias, c, x, tail);
  }
}

// One block's tiles of a segment: MR-row main tiles of 12 columns, then the tail (see
// conv3x3_panel_tiles).
template <int MR, typename At>
inline void conv3x3_block_tiles(const PanelTiles& p, const float* w_block, const float* bias,
                                float* const c[kTileRows], At at, int full_cols, int tail) {
  for (int x = 0; x < full_cols; x += kMainTileCols) conv3x3_tile<MR, kMainTileCols>(p, w_block, bias, at(x), x);
  switch (tail_tile_cols(tail)) {
    case 0:
      break;
    case 4:
      conv3x3_last_tile<MR, 4>(p, w_block, bias, c, at, full_cols, tail);
      break;
    case 8:
      conv3x3_last_tile<MR, 8>(p, w_block, bias, c, at, full_cols, tail);
      break;
    default:
      conv3x3_tail_tile<MR, kMainTileCols>(p, w_block, bias, c, full_cols, tail);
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
      conv3x3_block_tiles<kTileRows>(p, w_block, bias, c, at, full_cols, tail);
    } else {
      conv3x3_block_tiles<4>(p, w_block, bias, c, at, full_cols, tail);
    }
  }
}

// Stack panel: 64 KiB, enough for every XFeat layer in one chunk (the largest, 64 channels at 60
// columns, needs 46.5 KiB), so no tile reloads partial sums there. It exceeds the A53's 32 KiB L1,
// but each tile reads it as 3 * in_c short sequential runs, and the block's weights stay in L1.
constexpr int kPanelFloats = 16384;

// A panel row of one segment: its length and the offsets of taps kx = 1, 2 (PanelTiles).
struct PanelRow {
  int span;
  ptrdiff_t off1, off2;
};

// The kernel with stride Packing::kStride (out is out_c x ((h-1)/s+1) x ((w-1)/s+1)), output rows
// [row_begin, row_end). Per output row y and segment of at most Packing::kSegmentCols output
// columns, input rows s*y-1 .. s*y+1 of a chunk of input channels are packed into the stack panel,
// then every tile of the segment runs (conv3x3_panel_tiles). Chunks after the first reload the
// partial sums from out; only the last clamps. Packing supplies:
//   kStride, kSegmentCols;
//   PanelRow panel_row(int tile_cols): the panel row of a segment whose tiles compute tile_cols
//     columns (panel_tile_cols);
//   void pack_row(const float* src, int w, int x0, const PanelRow& row, float* dst): input row
//     src (nullptr: a padding row) from input column x0 = s*xs - 1 on, zeros outside 0..w-1.
template <typename Packing>
void conv3x3p1_panels(int in_c, int h, int w, const float* in, int out_c, const float* weights, const float* bias,
                      float* out, float out_min, float out_max, int row_begin, int row_end) {
  constexpr int s = Packing::kStride;
  assert(in_c > 0 && h > 0 && w > 0 && out_c > 0);
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr);
  assert(!(out_min > out_max));
  assert(static_cast<size_t>(std::max(in_c, out_c)) * h * w <= static_cast<size_t>(INT_MAX));
  const int out_h = (h - 1) / s + 1;
  const int out_w = (w - 1) / s + 1;
  assert(0 <= row_begin && row_begin <= row_end && row_end <= out_h);
  // Partial sums live in out between chunks, so it must not overlap the input it reads.
  assert(out + static_cast<size_t>(out_c) * out_h * out_w <= in || in + static_cast<size_t>(in_c) * h * w <= out);

  alignas(16) float panel[kPanelFloats];
  const size_t in_plane = static_cast<size_t>(h) * w;
  const size_t plane = static_cast<size_t>(out_h) * out_w;
  const size_t block_stride = static_cast<size_t>(in_c) * kTaps3x3 * kTileRows;
  for (int y = row_begin; y < row_end; ++y) {
    for (int xs = 0; xs < out_w; xs += Packing::kSegmentCols) {
      const int cols = std::min(Packing::kSegmentCols, out_w - xs);
      const PanelRow row = Packing::panel_row(panel_tile_cols(cols));
      // Balanced chunks: as few as fit the panel, equal in size.
      const int max_chunk = kPanelFloats / (3 * row.span);
      assert(max_chunk >= 1);
      const int chunks = (in_c + max_chunk - 1) / max_chunk;
      const int chunk = (in_c + chunks - 1) / chunks;
      for (int ic0 = 0; ic0 < in_c; ic0 += chunk) {
        const int n_ic = std::min(chunk, in_c - ic0);
        for (int ic = 0; ic < n_ic; ++ic) {
          for (int ky = 0; ky < 3; ++ky) {
            const int iy = s * y + ky - 1;
            const float* src = iy < 0 || iy >= h ? nullptr : in + (ic0 + ic) * in_plane + static_cast<size_t>(iy) * w;
            Packing::pack_row(src, w, s * xs - 1, row, panel + (ic * 3 + ky) * row.span);
          }
        }
        PanelTiles p;
        p.panel = panel;
        p.span = row.span;
        p.off1 = row.off1;
        p.off2 = row.off2;
        p.rows = n_ic * 3;
        p.weights = weights + static_cast<size_t>(ic0) * kTaps3x3 * kTileRows;
        p.block_stride = block_stride;
        p.bias = bias;
        p.out_c = out_c;
        p.out = out + static_cast<size_t>(y) * out_w + xs;
        p.plane = plane;
        p.cols = cols;
        p.first = ic0 == 0;
        p.last = ic0 + n_ic == in_c;
        p.out_min = out_min;
        p.out_max = out_max;
        conv3x3_panel_tiles(p);
      }
    }
  }
}

}  // namespace xfeat::kernels::neon
