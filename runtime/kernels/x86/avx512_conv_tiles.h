// The register tile every AVX-512 convolution kernel runs (f32_conv*__avx512f_8x32.cc): 8 output
// channels (one WeightLayout::kOutputBlocked8 block) x 32 pixels (2 zmm per channel, 16
// accumulators) of one output row, summed over `rows` input rows of `kTaps` taps each. A conv3x3
// passes a packed panel (one row per input channel and kernel row, kTaps = 3 column taps at fixed
// offsets); a conv1x1 passes its input itself (one row per input channel, kTaps = 1). Internal to
// runtime/kernels/x86/; compiled with -mavx512f only.
//
// Per row and tap: 2 input loads, 8 weight broadcasts, 16 FMAs, so the FMA ports set the pace.
// Tails: the last 1-31 columns of a row run as one 16- or 32-wide tile with masked loads and
// stores (AVX-512 masks cost nothing and never fault on the lanes they switch off).
#pragma once

#include <immintrin.h>

#include <algorithm>
#include <cstddef>

namespace xfeat::kernels::avx512 {

constexpr int kTileRows = 8;  // output channels of a tile: WeightLayout::kOutputBlocked8's block
constexpr int kVectorFloats = 16;
constexpr int kTileCols = 2 * kVectorFloats;  // 32

template <int kTaps>
struct ConvTiles {
  const float* in;               // row 0 of the tile rows, at the output row's column 0
  size_t span;                   // floats between rows of `in`
  int rows;                      // rows summed (input channels of the chunk, x 3 for a panel)
  ptrdiff_t offsets[kTaps];      // of each tap from the output column, in floats
  const float* weights;          // packed, at block 0 and the chunk's first row
  size_t block_stride;           // floats between weight blocks (all input channels of one block)
  const float* bias;             // packed bias (read only when `first`)
  int out_c;                     // output channels; the last block may be partial
  float* out;                    // output channel 0 at this output row and column 0
  size_t plane;                  // floats between output channels
  bool first, last;              // first chunk: start from the bias; last chunk: clamp
  float out_min, out_max;
};

// Lanes of a tile's two vectors for `cols` valid columns (>= 32: all).
struct TileMasks {
  __mmask16 v0, v1;
};
inline TileMasks tile_masks(int cols) {
  const auto lanes = [](int n) {
    return static_cast<__mmask16>(n >= kVectorFloats ? 0xffff : n <= 0 ? 0 : (1u << n) - 1);
  };
  return {lanes(cols), lanes(cols - kVectorFloats)};
}

// One 8 x (16 * kVectors) tile of `valid` (1..8) output channels at column x; with kMasked, only
// the lanes of `masks` are loaded and stored. Accumulators are named variables, not an array, so
// GCC keeps them in registers.
template <int kTaps, int kVectors, bool kMasked>
inline void conv_tile_8x32(const ConvTiles<kTaps>& p, const float* w, const float* bias, float* out, int valid, int x,
                           TileMasks masks) {
  static_assert(kVectors == 1 || kVectors == 2, "16- or 32-wide tiles");
  const auto load = [&](const float* src, int v) {
    const __mmask16 m = v == 0 ? masks.v0 : masks.v1;
    return kMasked ? _mm512_maskz_loadu_ps(m, src + v * kVectorFloats) : _mm512_loadu_ps(src + v * kVectorFloats);
  };
  const auto store = [&](float* dst, int v, __m512 value) {
    const __mmask16 m = v == 0 ? masks.v0 : masks.v1;
    if (kMasked) {
      _mm512_mask_storeu_ps(dst + v * kVectorFloats, m, value);
    } else {
      _mm512_storeu_ps(dst + v * kVectorFloats, value);
    }
  };
  // Rows past `valid` alias the last valid one (zero weights there): stored first, so the valid
  // row's value lands last.
  float* c[kTileRows];
  for (int r = 0; r < kTileRows; ++r) c[r] = out + static_cast<size_t>(std::min(r, valid - 1)) * p.plane + x;

  __m512 a0, a1, a2, a3, a4, a5, a6, a7;  // vector 0 of rows 0-7
  __m512 b0, b1, b2, b3, b4, b5, b6, b7;  // vector 1 (unused, and dropped, when kVectors == 1)
  b0 = b1 = b2 = b3 = b4 = b5 = b6 = b7 = _mm512_setzero_ps();
  if (p.first) {
    a0 = b0 = _mm512_set1_ps(bias[0]), a1 = b1 = _mm512_set1_ps(bias[1]);
    a2 = b2 = _mm512_set1_ps(bias[2]), a3 = b3 = _mm512_set1_ps(bias[3]);
    a4 = b4 = _mm512_set1_ps(bias[4]), a5 = b5 = _mm512_set1_ps(bias[5]);
    a6 = b6 = _mm512_set1_ps(bias[6]), a7 = b7 = _mm512_set1_ps(bias[7]);
  } else {  // a later chunk: continue the partial sums in out
    a0 = load(c[0], 0), a1 = load(c[1], 0), a2 = load(c[2], 0), a3 = load(c[3], 0);
    a4 = load(c[4], 0), a5 = load(c[5], 0), a6 = load(c[6], 0), a7 = load(c[7], 0);
    if (kVectors == 2) {
      b0 = load(c[0], 1), b1 = load(c[1], 1), b2 = load(c[2], 1), b3 = load(c[3], 1);
      b4 = load(c[4], 1), b5 = load(c[5], 1), b6 = load(c[6], 1), b7 = load(c[7], 1);
    }
  }
  const float* in = p.in + x;
  for (int row = 0; row < p.rows; ++row, in += p.span, w += kTaps * kTileRows) {
    for (int t = 0; t < kTaps; ++t) {
      const float* src = in + p.offsets[t];
      const __m512 x0 = load(src, 0);
      const __m512 x1 = kVectors == 2 ? load(src, 1) : x0;
      const float* wt = w + t * kTileRows;
      const auto fma = [&](int r, __m512& acc0, __m512& acc1) {
        const __m512 vw = _mm512_set1_ps(wt[r]);
        acc0 = _mm512_fmadd_ps(vw, x0, acc0);
        if (kVectors == 2) acc1 = _mm512_fmadd_ps(vw, x1, acc1);
      };
      fma(0, a0, b0), fma(1, a1, b1), fma(2, a2, b2), fma(3, a3, b3);
      fma(4, a4, b4), fma(5, a5, b5), fma(6, a6, b6), fma(7, a7, b7);
    }
  }
  const __m512 vmin = _mm512_set1_ps(p.out_min);
  const __m512 vmax = _mm512_set1_ps(p.out_max);
  const auto finish = [&](int r, __m512 acc0, __m512 acc1) {
    if (p.last) acc0 = _mm512_min_ps(_mm512_max_ps(acc0, vmin), vmax);
    store(c[r], 0, acc0);
    if (kVectors == 2) {
      if (p.last) acc1 = _mm512_min_ps(_mm512_max_ps(acc1, vmin), vmax);
      store(c[r], 1, acc1);
    }
  };
  finish(7, a7, b7), finish(6, a6, b6), finish(5, a5, b5), finish(4, a4, b4);
  finish(3, a3, b3), finish(2, a2, b2), finish(1, a1, b1), finish(0, a0, b0);
}

// Every output channel of p over columns [x_begin, x_end): full 32-wide tiles, then one masked
// tail tile 16 or 32 wide, per block of 8 channels.
template <int kTaps>
inline void conv_tiles(const ConvTiles<kTaps>& p, int x_begin, int x_end) {
  const TileMasks all = tile_masks(kTileCols);
  for (int oc = 0; oc < p.out_c; oc += kTileRows) {
    const float* w = p.weights + static_cast<size_t>(oc / kTileRows) * p.block_stride;
    const float* bias = p.bias + oc;
    float* out = p.out + static_cast<size_t>(oc) * p.plane;
    const int valid = std::min(kTileRows, p.out_c - oc);
    int x = x_begin;
    for (; x + kTileCols <= x_end; x += kTileCols) conv_tile_8x32<kTaps, 2, false>(p, w, bias, out, valid, x, all);
    const int rest = x_end - x;
    if (rest > kVectorFloats) {
      conv_tile_8x32<kTaps, 2, true>(p, w, bias, out, valid, x, tile_masks(rest));
    } else if (rest > 0) {
      conv_tile_8x32<kTaps, 1, true>(p, w, bias, out, valid, x, tile_masks(rest));
    }
  }
}

}  // namespace xfeat::kernels::avx512
