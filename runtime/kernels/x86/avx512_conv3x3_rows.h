// The driver both AVX-512 3x3 convolutions share (f32_conv3x3s1p1__avx512f_8x32,
// f32_conv3x3s2p1__avx512f_8x32): per output row and segment of columns, the three input rows of a
// chunk of input channels are copied into a zero-padded stack panel, so the tiles
// (avx512_conv_tiles.h) read all 9 taps without border tests. The strides differ only in the panel:
//   stride 1: panel row i = input column xs-1+i; taps kx = 0, 1, 2 at offsets 0, 1, 2;
//   stride 2: the padded row split into even and odd columns, E[i] = column 2(xs+i)-1 and
//             O[i] = column 2(xs+i); taps kx = 0, 1, 2 are E[x], O[x], E[x+1].
// Chunks after the first reload the partial sums from out; only the last clamps. The copy is
// about 1/(3 * out_c) of the multiply-adds. Internal to runtime/kernels/x86/; -mavx512f only.
#pragma once

#include <algorithm>
#include <cassert>
#include <climits>
#include <cstddef>

#include "runtime/kernels/x86/avx512_conv_tiles.h"

namespace xfeat::kernels::avx512 {

// 64 KiB of stack: every XFeat layer fits one chunk (the largest panel, 64 channels at 60
// columns, is 46.5 KiB), and a thread running these kernels needs that much stack.
constexpr int kPanelFloats = 16384;
constexpr int kSegmentCols = 256;  // output columns of a segment: 8 tiles

// Lanes l of a vector at columns x + l that lie in [begin, end).
inline __mmask16 lanes_in(int x, int begin, int end) {
  const int lo = std::clamp(begin - x, 0, kVectorFloats), hi = std::clamp(end - x, 0, kVectorFloats);
  const unsigned below_hi = hi >= kVectorFloats ? 0xffffu : (1u << hi) - 1;
  const unsigned below_lo = lo >= kVectorFloats ? 0xffffu : (1u << lo) - 1;
  return static_cast<__mmask16>(below_hi & ~below_lo);
}

// Panel row of input row `src` (nullptr: a padding row) for the segment of `n` output columns
// starting at output column xs. Columns outside 0..w-1 are zeros. Tiles mask their loads to the
// segment, so the row holds exactly the columns they read. Vector copies with masked loads:
// masked-off lanes are never read, so their addresses may lie outside the row.
template <int kStride>
void pack_panel_row(const float* src, int w, int xs, int n, float* dst);

template <>
inline void pack_panel_row<1>(const float* src, int w, int xs, int n, float* dst) {
  const int span = n + 2;
  const int x0 = xs - 1;
  for (int i = 0; i < span; i += kVectorFloats) {
    const __mmask16 store = lanes_in(i, 0, span);
    const __m512 v = src == nullptr ? _mm512_setzero_ps() : _mm512_maskz_loadu_ps(lanes_in(x0 + i, 0, w), src + x0 + i);
    _mm512_mask_storeu_ps(dst + i, store, v);
  }
}

// Stride 2: 32 input columns a step, unzipped into 16 even and 16 odd panel columns.
template <>
inline void pack_panel_row<2>(const float* src, int w, int xs, int n, float* dst) {
  float* even = dst;
  float* odd = dst + n + 1;
  const __m512i even_lanes = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd_lanes = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
  for (int i = 0; i <= n; i += kVectorFloats) {
    __m512 e = _mm512_setzero_ps(), o = _mm512_setzero_ps();
    if (src != nullptr) {
      const int x = 2 * (xs + i) - 1;  // even[i]'s column; odd[i] is x + 1
      const __m512 a = _mm512_maskz_loadu_ps(lanes_in(x, 0, w), src + x);
      const __m512 b = _mm512_maskz_loadu_ps(lanes_in(x + kVectorFloats, 0, w), src + x + kVectorFloats);
      e = _mm512_permutex2var_ps(a, even_lanes, b);
      o = _mm512_permutex2var_ps(a, odd_lanes, b);
    }
    _mm512_mask_storeu_ps(even + i, lanes_in(i, 0, n + 1), e);
    _mm512_mask_storeu_ps(odd + i, lanes_in(i, 0, n), o);
  }
}

template <int kStride>
void conv3x3_rows(int in_c, int h, int w, const float* in, int out_c, const float* weights, const float* bias,
                  float* out, float out_min, float out_max, int row_begin, int row_end) {
  assert(in_c > 0 && h > 0 && w > 0 && out_c > 0);
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr);
  assert(!(out_min > out_max));
  assert(static_cast<size_t>(std::max(in_c, out_c)) * h * w <= static_cast<size_t>(INT_MAX));
  const int out_h = kStride == 1 ? h : (h + 1) / 2;
  const int out_w = kStride == 1 ? w : (w + 1) / 2;
  assert(0 <= row_begin && row_begin <= row_end && row_end <= out_h);
  // Partial sums live in out between chunks, so it must not overlap the input it reads.
  assert(out + static_cast<size_t>(out_c) * out_h * out_w <= in || in + static_cast<size_t>(in_c) * h * w <= out);

  alignas(32) float panel[kPanelFloats];
  const size_t in_plane = static_cast<size_t>(h) * w;
  ConvTiles<3> p;
  p.in = panel;
  p.block_stride = static_cast<size_t>(in_c) * 9 * kTileRows;
  p.bias = bias;
  p.out_c = out_c;
  p.plane = static_cast<size_t>(out_h) * out_w;
  p.out_min = out_min;
  p.out_max = out_max;
  for (int y = row_begin; y < row_end; ++y) {
    for (int xs = 0; xs < out_w; xs += kSegmentCols) {
      const int cols = std::min(kSegmentCols, out_w - xs);
      const int span = kStride == 1 ? cols + 2 : 2 * cols + 1;
      // Balanced chunks: as few as fit the panel, equal in size.
      const int max_chunk = kPanelFloats / (3 * span);
      assert(max_chunk >= 1);
      const int chunks = (in_c + max_chunk - 1) / max_chunk;
      const int chunk = (in_c + chunks - 1) / chunks;
      p.span = static_cast<size_t>(span);
      p.offsets[0] = 0;
      p.offsets[1] = kStride == 1 ? 1 : cols + 1;
      p.offsets[2] = kStride == 1 ? 2 : 1;
      p.out = out + static_cast<size_t>(y) * out_w + xs;
      for (int ic0 = 0; ic0 < in_c; ic0 += chunk) {
        const int n_ic = std::min(chunk, in_c - ic0);
        for (int ic = 0; ic < n_ic; ++ic) {
          for (int ky = 0; ky < 3; ++ky) {
            const int iy = kStride * y + ky - 1;
            const float* src = iy < 0 || iy >= h ? nullptr : in + (ic0 + ic) * in_plane + static_cast<size_t>(iy) * w;
            pack_panel_row<kStride>(src, w, xs, cols, panel + (ic * 3 + ky) * span);
          }
        }
        p.rows = n_ic * 3;
        p.weights = weights + static_cast<size_t>(ic0) * 9 * kTileRows;
        p.first = ic0 == 0;
        p.last = ic0 + n_ic == in_c;
        // One tile column at a time over every output channel: its slice of the panel stays in L1.
        for (int x = 0; x < cols; x += kTileCols) conv_tiles(p, x, std::min(x + kTileCols, cols));
      }
    }
  }
}

}  // namespace xfeat::kernels::avx512
