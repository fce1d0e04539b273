// 3x3 convolution, stride 1, zero padding 1, bias and clamp fused, by Winograd F(4x4, 3x3)
// (winograd_f4x4_3x3.h): AVX-512F fp32. Mirrors f32_conv3x3s1p1_wino4x4__generic, the
// specification: the same transforms in the same order, the reductions in ascending input channel
// (with FMA); tolerance in kernels_avx512.h (tests/kernels/winograd_test.cc).
//
// Layout: in is in_c x h x w, out is out_c x h x w (CHW); weights WeightLayout::kWinograd4x4Blocked8
// ([ceil(out_c/8)][36][in_c][8]), bias kOutputBlocked8; scratch wino4x4_avx512_scratch_floats(in_c).
//
// One lane per tile: tiles [tile_begin, tile_end) (row-major from the top left) run in blocks of 16
// from tile_begin, one zmm of 16 tiles per value (a block may span rows of tiles: it is one or
// more runs of consecutive tiles of one tile row). Each tile's lane computes the same whatever
// block holds it, so any split into tile or output-channel ranges gives the same bits. Per block:
//  1. input transform: per channel and input row of the tiles, columns 0-3 and 4-7 of each tile
//     are loaded into 4 + 4 zmm (masked loads, one per run: zero padding, other runs' lanes and
//     the image's edges switched off), two rounds of unzips give the 6 columns with one tile per
//     lane, and V = B^T (d B) goes to scratch as V[36][in_c][16];
//  2. per pair of 8-channel weight blocks (or a last single one) and each of the 36 positions, the
//     GEMM M = U V over the input channels in 16 (8) accumulators: one V load and 16 (8)
//     broadcast-FMAs per channel, stored as M[36][16][16];
//  3. output transform Y = A^T (M A) per output channel + bias, clamp; two rounds of zips give each
//     tile row's pixels in order, stored with one masked store per run and vector.
// Tails: lanes past the block's tiles compute zeros that are never stored.
#include <immintrin.h>

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "runtime/kernels/winograd_f4x4_3x3.h"
#include "runtime/kernels/x86/kernels_avx512.h"

namespace xfeat::kernels {
namespace {

using winograd::kBlockChannels;
using winograd::kInputTile;
using winograd::kPositions;
using winograd::kTile;

constexpr int kLanes = 16;                   // tiles per block: one zmm
constexpr int kPairChannels = 2 * kBlockChannels;  // output channels of one GEMM call
static_assert(kWino4x4Avx512BlockTiles == kLanes && kWino4x4Avx512GemmChannels == kPairChannels,
              "the scratch of kernels_avx512.h");

// A run of consecutive tiles of one tile row, lanes [lane, lane + n) of the block. Its 64
// lane-ordered pixel positions p = 4 * lane' + column (4 per tile, in 4 zmm) map to image column
// x = first_x + p, valid for p in the run's lanes and x inside the image.
struct Run {
  int lane, n;
  int oy;       // top output row of the tiles
  int first_x;  // image column of position 0 (output column; input columns are 1 to the left)
  __mmask16 in_lo[4], in_hi[4];  // input columns x - 1 (tile columns 0-3) and x + 3 (4-7)
  __mmask16 out[4];              // output columns x
};

struct Block {
  int tiles, runs;
  Run run[kLanes];
};

__mmask16 lane_mask(int first_p, int end_p, int q, int x0, int x_begin, int x_end) {
  unsigned m = 0;
  for (int l = 0; l < kLanes; ++l) {
    const int p = q * kLanes + l, x = x0 + p;
    if (p >= first_p && p < end_p && x >= x_begin && x < x_end) m |= 1u << l;
  }
  return static_cast<__mmask16>(m);
}

Block make_block(int first, int count, int w) {
  const int tiles_x = winograd::tiles_x(w);
  Block b;
  b.tiles = count;
  b.runs = 0;
  for (int i = 0; i < count;) {
    const int t = first + i;
    const int n = std::min(count - i, tiles_x - t % tiles_x);
    Run& r = b.run[b.runs++];
    r.lane = i;
    r.n = n;
    r.oy = t / tiles_x * kTile;
    r.first_x = t % tiles_x * kTile - kTile * i;
    for (int q = 0; q < 4; ++q) {
      r.in_lo[q] = lane_mask(kTile * i, kTile * (i + n), q, r.first_x - 1, 0, w);
      r.in_hi[q] = lane_mask(kTile * i, kTile * (i + n), q, r.first_x + 3, 0, w);
      r.out[q] = lane_mask(kTile * i, kTile * (i + n), q, r.first_x, 0, w);
    }
    i += n;
  }
  return b;
}

// Lane permutations of two zmm (a: lanes 0-15, b: 16-31). Function-local constants: a TU of
// -mavx512f code may not run any at static initialisation (the CPU may lack it).
inline __m512 even(__m512 a, __m512 b) {
  return _mm512_permutex2var_ps(a, _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30), b);
}
inline __m512 odd(__m512 a, __m512 b) {
  return _mm512_permutex2var_ps(a, _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31), b);
}
inline __m512 zip_lo(__m512 a, __m512 b) {
  return _mm512_permutex2var_ps(a, _mm512_setr_epi32(0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23), b);
}
inline __m512 zip_hi(__m512 a, __m512 b) {
  return _mm512_permutex2var_ps(a, _mm512_setr_epi32(8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31), b);
}

// V[36][in_c][16] of the block's tiles.
void transform_input(int in_c, int h, int w, const float* in, const Block& b, float* v) {
  const size_t plane = static_cast<size_t>(h) * w;
  for (int ic = 0; ic < in_c; ++ic) {
    const float* src = in + ic * plane;
    __m512 t[kInputTile][kInputTile];  // d B, row by row
    for (int r = 0; r < kInputTile; ++r) {
      __m512 lo[4], hi[4];  // position 4 * tile + c: columns c and c + 4 of each tile
      for (int q = 0; q < 4; ++q) lo[q] = hi[q] = _mm512_setzero_ps();
      for (int s = 0; s < b.runs; ++s) {
        const Run& run = b.run[s];
        const int y = run.oy - 1 + r;
        if (y < 0 || y >= h) continue;
        // Masked-off lanes are never read, so the addresses may lie outside the row.
        const float* row = src + static_cast<ptrdiff_t>(y) * w + run.first_x;
        for (int q = 0; q < 4; ++q) {
          lo[q] = _mm512_mask_loadu_ps(lo[q], run.in_lo[q], row - 1 + q * kLanes);
          hi[q] = _mm512_mask_loadu_ps(hi[q], run.in_hi[q], row + 3 + q * kLanes);
        }
      }
      // Unzip twice: 4 * tile + c -> (c even/odd, tile) -> column c, one tile per lane.
      const __m512 e01 = even(lo[0], lo[1]), o01 = odd(lo[0], lo[1]);
      const __m512 e23 = even(lo[2], lo[3]), o23 = odd(lo[2], lo[3]);
      const __m512 h01 = even(hi[0], hi[1]), g01 = odd(hi[0], hi[1]);
      const __m512 h23 = even(hi[2], hi[3]), g23 = odd(hi[2], hi[3]);
      const __m512 d[kInputTile] = {even(e01, e23), even(o01, o23), odd(e01, e23),
                                    odd(o01, o23),  even(h01, h23), even(g01, g23)};
      winograd::input_transform_1d(d, t[r]);
    }
    for (int c = 0; c < kInputTile; ++c) {
      const __m512 col[kInputTile] = {t[0][c], t[1][c], t[2][c], t[3][c], t[4][c], t[5][c]};
      __m512 o[kInputTile];
      winograd::input_transform_1d(col, o);
      for (int r = 0; r < kInputTile; ++r)
        _mm512_storeu_ps(v + (static_cast<size_t>(r * kInputTile + c) * in_c + ic) * kLanes, o[r]);
    }
  }
}

// M[p][16][16] (rows 8-15 only when kBlocks == 2) = sum over ic of U[p][ic][8 * kBlocks] x V[p][ic][16]
// for the weight blocks at u and u + block_weights.
template <int kBlocks>
void multiply(int in_c, const float* u, size_t block_weights, const float* v, float* m) {
  constexpr int kRows = kBlockChannels * kBlocks;
  for (int p = 0; p < kPositions; ++p) {
    __m512 acc[kRows];
#pragma GCC unroll 16
    for (int j = 0; j < kRows; ++j) acc[j] = _mm512_setzero_ps();
    const float* u0 = u + static_cast<size_t>(p) * in_c * kBlockChannels;
    const float* u1 = u0 + block_weights;
    const float* vp = v + static_cast<size_t>(p) * in_c * kLanes;
    for (int ic = 0; ic < in_c; ++ic) {
      const __m512 x = _mm512_loadu_ps(vp + ic * kLanes);
      const float* w0 = u0 + ic * kBlockChannels;
      const float* w1 = u1 + ic * kBlockChannels;
#pragma GCC unroll 16
      for (int j = 0; j < kRows; ++j)
        acc[j] = _mm512_fmadd_ps(_mm512_set1_ps(j < kBlockChannels ? w0[j] : w1[j - kBlockChannels]), x, acc[j]);
    }
#pragma GCC unroll 16
    for (int j = 0; j < kRows; ++j) _mm512_storeu_ps(m + (p * kPairChannels + j) * kLanes, acc[j]);
  }
}

// Output channel j of the GEMM call: Y = A^T (M A) + bias, clamped, into its plane `out`.
void transform_output(const float* m, int j, float bias, int h, int w, const Block& b, float* out, float out_min,
                      float out_max) {
  const __m512 vbias = _mm512_set1_ps(bias), vmin = _mm512_set1_ps(out_min), vmax = _mm512_set1_ps(out_max);
  __m512 t[kInputTile][kTile];  // M A, row by row
  for (int r = 0; r < kInputTile; ++r) {
    __m512 row[kInputTile];
    for (int c = 0; c < kInputTile; ++c) row[c] = _mm512_loadu_ps(m + ((r * kInputTile + c) * kPairChannels + j) * kLanes);
    winograd::output_transform_1d(row, t[r]);
  }
  __m512 y[kTile][kTile];  // y[row][col], lane = tile
  for (int c = 0; c < kTile; ++c) {
    const __m512 col[kInputTile] = {t[0][c], t[1][c], t[2][c], t[3][c], t[4][c], t[5][c]};
    __m512 o[kTile];
    winograd::output_transform_1d(col, o);
    for (int r = 0; r < kTile; ++r) y[r][c] = _mm512_min_ps(_mm512_max_ps(_mm512_add_ps(o[r], vbias), vmin), vmax);
  }
  for (int r = 0; r < kTile; ++r) {
    // Zip twice: (column, tile) -> position 4 * tile + column, the tiles' pixels in row order.
    const __m512 p02l = zip_lo(y[r][0], y[r][2]), p02h = zip_hi(y[r][0], y[r][2]);
    const __m512 p13l = zip_lo(y[r][1], y[r][3]), p13h = zip_hi(y[r][1], y[r][3]);
    const __m512 pixels[4] = {zip_lo(p02l, p13l), zip_hi(p02l, p13l), zip_lo(p02h, p13h), zip_hi(p02h, p13h)};
    for (int s = 0; s < b.runs; ++s) {
      const Run& run = b.run[s];
      const int oy = run.oy + r;
      if (oy >= h) continue;
      float* dst = out + static_cast<ptrdiff_t>(oy) * w + run.first_x;
      for (int q = 0; q < 4; ++q) _mm512_mask_storeu_ps(dst + q * kLanes, run.out[q], pixels[q]);
    }
  }
}

}  // namespace

void f32_conv3x3s1p1_wino4x4__avx512f_16x16(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                                            const float* bias, float* out, float out_min, float out_max,
                                            int tile_begin, int tile_end, float* scratch) {
  assert(in_c > 0 && h > 0 && w > 0 && out_c > 0);
  assert(0 <= tile_begin && tile_begin <= tile_end && tile_end <= winograd::tile_count(h, w));
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr && scratch != nullptr);
  assert(!(out_min > out_max));
  float* v = scratch;                                                       // V[36][in_c][16]
  float* m = scratch + static_cast<size_t>(kPositions) * in_c * kLanes;  // M[36][16][16]
  const size_t plane = static_cast<size_t>(h) * w;
  const size_t block_weights = static_cast<size_t>(kPositions) * in_c * kBlockChannels;
  for (int t0 = tile_begin; t0 < tile_end; t0 += kLanes) {
    const Block b = make_block(t0, std::min(kLanes, tile_end - t0), w);
    transform_input(in_c, h, w, in, b, v);
    for (int oc0 = 0; oc0 < out_c; oc0 += kPairChannels) {
      const float* u = weights + static_cast<size_t>(oc0 / kBlockChannels) * block_weights;
      if (out_c - oc0 > kBlockChannels) multiply<2>(in_c, u, block_weights, v, m);
      else multiply<1>(in_c, u, block_weights, v, m);
      for (int j = 0; j < std::min(kPairChannels, out_c - oc0); ++j)
        transform_output(m, j, bias[oc0 + j], h, w, b, out + (oc0 + j) * plane, out_min, out_max);
    }
  }
}

}  // namespace xfeat::kernels
