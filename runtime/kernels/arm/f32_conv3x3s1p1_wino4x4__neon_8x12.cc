// 3x3 convolution, stride 1, zero padding 1, bias and clamp fused, by Winograd F(4x4, 3x3)
// (winograd_f4x4_3x3.h): NEON fp32 (ARMv8.0 AdvSIMD). Mirrors f32_conv3x3s1p1_wino4x4__generic,
// the specification: the same transforms in the same order, the reductions in ascending input
// channel; both are tested against the exact convolution with the Winograd bound
// (tests/kernels/winograd_test.cc).
//
// Layout: in is in_c x h x w, out is out_c x h x w (CHW); weights WeightLayout::kWinograd4x4Blocked8
// ([ceil(out_c/8)][36][in_c][8]), bias kOutputBlocked8; scratch winograd::scratch_floats(in_c).
//
// Tiles [tile_begin, tile_end) (winograd::tile_count: row-major from the top left) run in blocks of
// 12 from tile_begin (a block may span rows of tiles, so every block but the range's last fills the
// 8 x 12 register tile). Each tile's lane of the GEMM and the transforms is the same whatever block
// holds it, so any split into tile ranges (the threads') gives the same bits. Per block:
//  1. input transform, 4 tiles per vector: each channel's 6 input rows of the block's tiles are
//     copied into two zero-padded stack panels, two vld4q per row de-interleave the 6 columns of
//     4 tiles, and V = B^T (d B) goes to scratch as V[36][in_c][12];
//  2. per block of 8 output channels and each of the 36 positions, the GEMM M = U V over the input
//     channels in an 8 x 12 register tile (neon_tile.h: one 8-float weight column, three 4-float V
//     loads, 24 fmla by lane per channel), stored as M[36][8][12];
//  3. output transform Y = A^T (M A) per output channel, 4 tiles per vector, + bias, clamp; a 4x4
//     transpose turns it into each tile's 4 columns, stored where the image has them.
// Tails: a last block of 1-11 tiles runs 4-, 8- or 12-wide (the extra tiles repeat its last tile;
// their outputs are not stored); tiles sticking out of the image store only their pixels inside it.
#include <arm_neon.h>

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/arm/neon_tile.h"
#include "runtime/kernels/winograd_f4x4_3x3.h"

namespace xfeat::kernels {
namespace {

using winograd::kBlockChannels;
using winograd::kBlockTiles;
using winograd::kInputTile;
using winograd::kPositions;
using winograd::kTile;

static_assert(kBlockChannels == neon::kTileRows && kBlockTiles == neon::kMainTileCols,
              "a GEMM block is one 8 x 12 register tile");
// A block: up to 12 tiles in row-major tile order (it may span rows of tiles), and each tile's
// output position.
struct TileBlock {
  int tiles;                         // 1..12
  int tiles4;                        // rounded up to 4: the GEMM's width
  int oy[kBlockTiles], ox[kBlockTiles];  // top left output pixel of each tile
};

TileBlock make_block(int first, int count, int tiles_x) {
  TileBlock b;
  b.tiles = count;
  b.tiles4 = (count + 3) / 4 * 4;
  for (int i = 0; i < kBlockTiles; ++i) {
    const int t = first + std::min(i, count - 1);  // tiles past the block repeat the last one (not stored)
    b.oy[i] = t / tiles_x * kTile;
    b.ox[i] = t % tiles_x * kTile;
  }
  return b;
}

// Image columns x .. x + 3 of row `src`, zero outside 0..w-1.
inline float32x4_t load_columns(const float* src, int w, int x) {
  if (x >= 0 && x + 4 <= w) return vld1q_f32(src + x);
  float lanes[4];
  for (int k = 0; k < 4; ++k) lanes[k] = x + k >= 0 && x + k < w ? src[x + k] : 0.0f;
  return vld1q_f32(lanes);
}

// The panels of a run of n consecutive tiles of one tile row: lo[i] = image row `src` (nullptr:
// all padding) at column x0 + i, hi[i] at column x0 + 4 + i, zero outside 0..w-1, i < 4n. hi is lo
// 4 columns on, so each 4 columns are loaded once and stored twice.
void copy_run(const float* src, int w, int x0, int n, float* lo, float* hi) {
  const int floats = kTile * n;
  if (src == nullptr) {
    std::fill(lo, lo + floats, 0.0f);
    std::fill(hi, hi + floats, 0.0f);
    return;
  }
  float32x4_t v = load_columns(src, w, x0);
  for (int i = 0; i < floats; i += kTile) {
    const float32x4_t next = load_columns(src, w, x0 + i + kTile);
    vst1q_f32(lo + i, v);
    vst1q_f32(hi + i, next);
    v = next;
  }
}

// V[36][in_c][12] of the block's tiles. Per channel and input row r of the tiles, two panels: lo
// holds columns 0-3 of tile i at 4i..4i+3, hi its columns 4-5 at 4i, 4i+1 (4i+2, 4i+3 are the next
// ones, unused), so one vld4q of each de-interleaves the 6 columns of 4 tiles. Within a row of
// tiles both are contiguous copies of the image row (hi 4 columns on), so each run of tiles of
// one tile row is one pass over the image row (copy_run).
void transform_input(int in_c, int h, int w, const float* in, const TileBlock& b, float* v) {
  float lo[kInputTile][kTile * kBlockTiles], hi[kInputTile][kTile * kBlockTiles];
  const size_t plane = static_cast<size_t>(h) * w;
  for (int ic = 0; ic < in_c; ++ic) {
    const float* src = in + ic * plane;
    for (int i = 0; i < b.tiles4;) {
      int n = 1;  // tiles of this run: same tile row, consecutive
      while (i + n < b.tiles4 && b.oy[i + n] == b.oy[i] && b.ox[i + n] == b.ox[i] + n * kTile) ++n;
      for (int r = 0; r < kInputTile; ++r) {
        const int y = b.oy[i] - 1 + r;
        const float* row = y >= 0 && y < h ? src + static_cast<size_t>(y) * w : nullptr;
        copy_run(row, w, b.ox[i] - 1, n, lo[r] + kTile * i, hi[r] + kTile * i);
      }
      i += n;
    }
    for (int i0 = 0; i0 < b.tiles4; i0 += 4) {
      float32x4_t t[kInputTile][kInputTile];  // d B, row by row
      for (int r = 0; r < kInputTile; ++r) {
        const float32x4x4_t a = vld4q_f32(lo[r] + kTile * i0);  // columns 0-3 of the 4 tiles
        const float32x4x4_t c = vld4q_f32(hi[r] + kTile * i0);  // columns 4-5
        const float32x4_t d[kInputTile] = {a.val[0], a.val[1], a.val[2], a.val[3], c.val[0], c.val[1]};
        winograd::input_transform_1d(d, t[r]);
      }
      for (int c = 0; c < kInputTile; ++c) {
        const float32x4_t col[kInputTile] = {t[0][c], t[1][c], t[2][c], t[3][c], t[4][c], t[5][c]};
        float32x4_t o[kInputTile];
        winograd::input_transform_1d(col, o);
        for (int r = 0; r < kInputTile; ++r)
          vst1q_f32(v + (static_cast<size_t>(r * kInputTile + c) * in_c + ic) * kBlockTiles + i0, o[r]);
      }
    }
  }
}

// M[p][8][12] = sum over ic of U[p][ic][8] x V[p][ic][NR] for the 8 output channels at `u`.
// Not inlined: the asm tile clobbers every vector register, and inlined beside the transforms it
// changes their register allocation (transform_output's loop: 26 instructions instead of 23).
template <int NR>
__attribute__((noinline)) void multiply(int in_c, const float* u, const float* v, float* m) {
  static const float kZero[kBlockChannels] = {};
  for (int p = 0; p < kPositions; ++p) {
    const float* up = u + static_cast<size_t>(p) * in_c * kBlockChannels;
    const float* vp = v + static_cast<size_t>(p) * in_c * kBlockTiles;
    float* c[kBlockChannels];
    for (int j = 0; j < kBlockChannels; ++j) c[j] = m + (p * kBlockChannels + j) * kBlockTiles;
    if constexpr (NR == kBlockTiles) {
      neon::main_tile_8x12(neon::consecutive_steps(up, vp, kBlockTiles, in_c), kZero, c, 0, false, 0.0f, 0.0f);
    } else {
      neon::Tile<kBlockChannels, NR> t;
      t.set_bias(kZero);
      for (int ic = 0; ic < in_c; ++ic) t.fma(up + ic * kBlockChannels, vp + ic * kBlockTiles);
      t.store(c, 0);
    }
  }
}

// Output channel j of the block: Y = A^T (M A) + bias, clamped, into its plane `out`.
void transform_output(const float* m, int j, float bias, int h, int w, const TileBlock& b, float* out,
                      float out_min, float out_max) {
  const int nt = b.tiles;
  const float32x4_t vbias = vdupq_n_f32(bias), vmin = vdupq_n_f32(out_min), vmax = vdupq_n_f32(out_max);
  for (int i0 = 0; i0 < nt; i0 += 4) {
    float32x4_t t[kInputTile][kTile];  // M A, row by row
    for (int r = 0; r < kInputTile; ++r) {
      float32x4_t row[kInputTile];
      for (int c = 0; c < kInputTile; ++c)
        row[c] = vld1q_f32(m + ((r * kInputTile + c) * kBlockChannels + j) * kBlockTiles + i0);
      winograd::output_transform_1d(row, t[r]);
    }
    float32x4_t y[kTile][kTile];  // y[row][col], lane = tile
    for (int c = 0; c < kTile; ++c) {
      const float32x4_t col[kInputTile] = {t[0][c], t[1][c], t[2][c], t[3][c], t[4][c], t[5][c]};
      float32x4_t o[kTile];
      winograd::output_transform_1d(col, o);
      for (int r = 0; r < kTile; ++r) y[r][c] = neon::clamp_f32x4(vaddq_f32(o[r], vbias), vmin, vmax);
    }
    const int tiles = std::min(4, nt - i0);
    for (int r = 0; r < kTile; ++r) {
      // Transpose: lane i of y[r][c] is tile i's column c.
      const float32x4_t a01 = vtrn1q_f32(y[r][0], y[r][1]), b01 = vtrn2q_f32(y[r][0], y[r][1]);
      const float32x4_t a23 = vtrn1q_f32(y[r][2], y[r][3]), b23 = vtrn2q_f32(y[r][2], y[r][3]);
      const float32x4_t tile_cols[4] = {
          vreinterpretq_f32_f64(vtrn1q_f64(vreinterpretq_f64_f32(a01), vreinterpretq_f64_f32(a23))),
          vreinterpretq_f32_f64(vtrn1q_f64(vreinterpretq_f64_f32(b01), vreinterpretq_f64_f32(b23))),
          vreinterpretq_f32_f64(vtrn2q_f64(vreinterpretq_f64_f32(a01), vreinterpretq_f64_f32(a23))),
          vreinterpretq_f32_f64(vtrn2q_f64(vreinterpretq_f64_f32(b01), vreinterpretq_f64_f32(b23)))};
      for (int i = 0; i < tiles; ++i) {
        const int oy = b.oy[i0 + i] + r, ox = b.ox[i0 + i];
        if (oy >= h) continue;
        float* dst = out + static_cast<size_t>(oy) * w;
        if (ox + kTile <= w) {
          vst1q_f32(dst + ox, tile_cols[i]);
        } else {
          float lanes[4];
          vst1q_f32(lanes, tile_cols[i]);
          for (int c = 0; ox + c < w; ++c) dst[ox + c] = lanes[c];
        }
      }
    }
  }
}

}  // namespace

void f32_conv3x3s1p1_wino4x4__neon_8x12(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                                        const float* bias, float* out, float out_min, float out_max, int tile_begin,
                                        int tile_end, float* scratch) {
  assert(in_c > 0 && h > 0 && w > 0 && out_c > 0);
  assert(0 <= tile_begin && tile_begin <= tile_end && tile_end <= winograd::tile_count(h, w));
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr && scratch != nullptr);
  assert(!(out_min > out_max));
  float* v = scratch;                                                            // V[36][in_c][12]
  float* m = scratch + static_cast<size_t>(kPositions) * in_c * kBlockTiles;  // M[36][8][12]
  const size_t plane = static_cast<size_t>(h) * w;
  const size_t block_weights = static_cast<size_t>(kPositions) * in_c * kBlockChannels;
  const int tiles_x = winograd::tiles_x(w);
  for (int t0 = tile_begin; t0 < tile_end; t0 += kBlockTiles) {
    const TileBlock b = make_block(t0, std::min(kBlockTiles, tile_end - t0), tiles_x);
    transform_input(in_c, h, w, in, b, v);
    for (int oc0 = 0; oc0 < out_c; oc0 += kBlockChannels) {
      const float* u = weights + static_cast<size_t>(oc0 / kBlockChannels) * block_weights;
      if (b.tiles4 == 12) multiply<12>(in_c, u, v, m);
      else if (b.tiles4 == 8) multiply<8>(in_c, u, v, m);
      else multiply<4>(in_c, u, v, m);
      for (int j = 0; j < std::min(kBlockChannels, out_c - oc0); ++j)
        transform_output(m, j, bias[oc0 + j], h, w, b, out + (oc0 + j) * plane, out_min, out_max);
    }
  }
}

}  // namespace xfeat::kernels
