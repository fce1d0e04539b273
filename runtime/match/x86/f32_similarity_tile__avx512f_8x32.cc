// Similarity tile (see runtime/match/f32_similarity_tile.h): AVX-512F fp32, 8 descriptor rows x 32
// columns per register tile (16 zmm accumulators). Mirrors f32_similarity_tile__generic, the
// specification.
//
// Layout as the generic kernel: a is rows x 64 (row-major), b_t is 64 rows of `cols` floats,
// b_t_stride apart; sim rows are sim_stride apart. Per dimension k: two 16-float loads of b_t, one
// broadcast of each row's a[k], 16 FMAs; summed in ascending k as the generic kernel.
// Tolerance: |avx512 - generic| <= 4 * FLT_EPSILON * sqrt(64) * sum_k |a_k * b_k| (this kernel
// fuses the multiply-adds, the generic one rounds each product), as for the NEON tile.
// Tails: rows past the last multiple of 8 alias the last valid row (same values, stored in
// descending order); the last 1-31 columns are loaded and stored with masks, so nothing past
// `cols` is read or written.
#include "runtime/match/x86/f32_similarity_tile_avx512.h"

#include <immintrin.h>

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "runtime/match/x86/avx512_tile_lanes.h"
#include "xfeat/features.h"

namespace xfeat {
namespace {

using avx512_tile::kCols;
using avx512_tile::kRows;
using avx512_tile::kVectorFloats;
using avx512_tile::lanes;

// 8 rows x the columns of masks m0, m1 (all 32 for a full tile).
void tile_8x32(const float* const a[kRows], const float* b_t, size_t b_t_stride, __mmask16 m0, __mmask16 m1,
               float* const c[kRows]) {
  __m512 a0 = _mm512_setzero_ps(), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0, a6 = a0, a7 = a0;  // columns 0-15
  __m512 b0 = a0, b1 = a0, b2 = a0, b3 = a0, b4 = a0, b5 = a0, b6 = a0, b7 = a0;                    // 16-31
  for (int k = 0; k < kDescriptorDim; ++k, b_t += b_t_stride) {
    const __m512 x0 = _mm512_maskz_loadu_ps(m0, b_t);
    const __m512 x1 = _mm512_maskz_loadu_ps(m1, b_t + kVectorFloats);
    const auto fma = [&](int r, __m512& acc0, __m512& acc1) {
      const __m512 va = _mm512_set1_ps(a[r][k]);
      acc0 = _mm512_fmadd_ps(va, x0, acc0);
      acc1 = _mm512_fmadd_ps(va, x1, acc1);
    };
    fma(0, a0, b0), fma(1, a1, b1), fma(2, a2, b2), fma(3, a3, b3);
    fma(4, a4, b4), fma(5, a5, b5), fma(6, a6, b6), fma(7, a7, b7);
  }
  // Descending rows: aliased rows carry the same values as the row they alias.
  const auto store = [&](int r, __m512 v0, __m512 v1) {
    _mm512_mask_storeu_ps(c[r], m0, v0);
    _mm512_mask_storeu_ps(c[r] + kVectorFloats, m1, v1);
  };
  store(7, a7, b7), store(6, a6, b6), store(5, a5, b5), store(4, a4, b4);
  store(3, a3, b3), store(2, a2, b2), store(1, a1, b1), store(0, a0, b0);
}

}  // namespace

void f32_similarity_tile__avx512f_8x32(const float* a, int rows, const float* b_t, int b_t_stride, int cols,
                                       float* sim, int sim_stride) {
  assert(rows > 0 && cols > 0);
  assert(cols <= b_t_stride && cols <= sim_stride);
  assert(a != nullptr && b_t != nullptr && sim != nullptr);
  for (int r = 0; r < rows; r += kRows) {
    const float* ar[kRows];
    float* cr[kRows];
    for (int j = 0; j < kRows; ++j) {
      const int row = std::min(r + j, rows - 1);  // alias past the last row
      ar[j] = a + static_cast<size_t>(row) * kDescriptorDim;
      cr[j] = sim + static_cast<size_t>(row) * sim_stride;
    }
    for (int c = 0; c < cols; c += kCols) {
      const int n = std::min(kCols, cols - c);
      float* cc[kRows];
      for (int j = 0; j < kRows; ++j) cc[j] = cr[j] + c;
      tile_8x32(ar, b_t + c, static_cast<size_t>(b_t_stride), lanes(n), lanes(n - kVectorFloats), cc);
    }
  }
}

}  // namespace xfeat
