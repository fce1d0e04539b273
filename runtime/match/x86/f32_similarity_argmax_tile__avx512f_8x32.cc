// Fused similarity + argmax tile (see runtime/match/f32_similarity_argmax_tile.h): AVX-512F fp32,
// 8 descriptor rows x 32 columns per register tile (16 zmm accumulators).
//
// The similarities are those of f32_similarity_tile__avx512f_8x32, bit for bit (the same chain of
// fused multiply-adds from 0 in ascending k), so this kernel's maxima are exactly
// fold_similarity_maxima of that tile's output, which the tests check.
// The fold: a running maximum changes only a few times along a row or column, so each block first
// checks, with max and compare only, whether any of its similarities beats a row's or a column's
// best; only then does it update that side exactly (first index on ties).
// Tails: rows past the last multiple of 8 alias the last valid row (same values, which never beat
// themselves); the last 1-31 columns are loaded with masks and set to -inf, and column maxima are
// loaded and stored with the same masks, so nothing past `cols` is read or written.
#include <immintrin.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>

#include "xfeat/features.h"
#include "runtime/match/x86/avx512_tile_lanes.h"
#include "runtime/match/x86/f32_similarity_tile_avx512.h"

namespace xfeat {
namespace {

using avx512_tile::kCols;
using avx512_tile::kRows;
using avx512_tile::kVectorFloats;
using avx512_tile::lanes;

// _mm512_max_ps's undefined pass-through operand trips GCC 12's -Wmaybe-uninitialized.
inline __m512 max16(__m512 a, __m512 b) { return _mm512_maskz_max_ps(0xffff, a, b); }

struct Block {
  __m512 acc[kRows][2];  // [row][columns 0-15, 16-31]
};

inline void dot_8x32(const float* const a[kRows], const float* b_t, size_t b_t_stride, __mmask16 m0, __mmask16 m1,
                     Block* out) {
  __m512 acc[kRows][2];
  for (int j = 0; j < kRows; ++j) acc[j][0] = acc[j][1] = _mm512_setzero_ps();
  for (int k = 0; k < kDescriptorDim; ++k, b_t += b_t_stride) {
    const __m512 x0 = _mm512_maskz_loadu_ps(m0, b_t);
    const __m512 x1 = _mm512_maskz_loadu_ps(m1, b_t + kVectorFloats);
    for (int j = 0; j < kRows; ++j) {
      const __m512 va = _mm512_set1_ps(a[j][k]);
      acc[j][0] = _mm512_fmadd_ps(va, x0, acc[j][0]);
      acc[j][1] = _mm512_fmadd_ps(va, x1, acc[j][1]);
    }
  }
  const __m512 lowest = _mm512_set1_ps(-INFINITY);
  for (int j = 0; j < kRows; ++j) {  // columns past the tile lose every comparison
    out->acc[j][0] = _mm512_mask_blend_ps(m0, lowest, acc[j][0]);
    out->acc[j][1] = _mm512_mask_blend_ps(m1, lowest, acc[j][1]);
  }
}

// (_mm512_reduce_max_ps trips GCC 12's -Wmaybe-uninitialized; this runs rarely.)
inline float horizontal_max(__m512 v) {
  alignas(64) float lanes[kVectorFloats];
  _mm512_store_ps(lanes, v);
  float m = lanes[0];
  for (int i = 1; i < kVectorFloats; ++i) m = std::max(m, lanes[i]);
  return m;
}

// Columns [16h, 16h + 16) of the block: rows in ascending order, a strictly greater one wins.
inline void update_columns(const Block& blk, int h, __mmask16 mask, const int32_t row_index[kRows], float* col_best,
                           int32_t* col_arg) {
  __m512 best = _mm512_mask_loadu_ps(_mm512_set1_ps(-INFINITY), mask, col_best);
  __m512i arg = _mm512_maskz_loadu_epi32(mask, col_arg);
  for (int j = 0; j < kRows; ++j) {
    const __mmask16 gt = _mm512_cmp_ps_mask(blk.acc[j][h], best, _CMP_GT_OQ);
    best = _mm512_mask_mov_ps(best, gt, blk.acc[j][h]);
    arg = _mm512_mask_mov_epi32(arg, gt, _mm512_set1_epi32(row_index[j]));
  }
  _mm512_mask_storeu_ps(col_best, mask, best);
  _mm512_mask_storeu_epi32(col_arg, mask, arg);
}

}  // namespace

void f32_similarity_argmax_tile__avx512f_8x32(const float* a, int rows, int row0, const float* b_t, int b_t_stride,
                                              int cols, int col0, const SimilarityMaxima& m) {
  assert(rows > 0 && cols > 0 && cols <= b_t_stride);
  for (int r = 0; r < rows; r += kRows) {
    const float* ar[kRows];
    int local[kRows];      // tile row of each register row (past the last: the last)
    int32_t index[kRows];  // its matrix row
    for (int j = 0; j < kRows; ++j) {
      local[j] = std::min(r + j, rows - 1);
      ar[j] = a + static_cast<size_t>(local[j]) * kDescriptorDim;
      index[j] = row0 + local[j];
    }
    for (int c = 0; c < cols; c += kCols) {
      const __mmask16 m0 = lanes(cols - c), m1 = lanes(cols - c - kVectorFloats);
      Block blk;
      dot_8x32(ar, b_t + c, static_cast<size_t>(b_t_stride), m0, m1, &blk);
      // Which side changes: any row maximum above its best, any column maximum above its best.
      __m512 row_max[kRows];
      __mmask16 rows_beaten = 0;
      __m512 col_max0 = blk.acc[0][0], col_max1 = blk.acc[0][1];
      for (int j = 0; j < kRows; ++j) {
        row_max[j] = max16(blk.acc[j][0], blk.acc[j][1]);
        rows_beaten |= _mm512_cmp_ps_mask(row_max[j], _mm512_set1_ps(m.row_best[local[j]]), _CMP_GT_OQ);
        if (j > 0) col_max0 = max16(col_max0, blk.acc[j][0]), col_max1 = max16(col_max1, blk.acc[j][1]);
      }
      const __m512 lowest = _mm512_set1_ps(-INFINITY);
      const __mmask16 cols_beaten =
          _mm512_mask_cmp_ps_mask(m0, col_max0, _mm512_mask_loadu_ps(lowest, m0, m.col_best + c), _CMP_GT_OQ) |
          _mm512_mask_cmp_ps_mask(m1, col_max1, _mm512_mask_loadu_ps(lowest, m1, m.col_best + c + kVectorFloats),
                                  _CMP_GT_OQ);
      if (rows_beaten != 0) {
        for (int j = 0; j < kRows; ++j) {  // ascending rows: an aliased row never beats itself
          const float row_best = horizontal_max(row_max[j]);
          if (!(row_best > m.row_best[local[j]])) continue;
          const __m512 vmax = _mm512_set1_ps(row_best);
          const uint32_t eq = _mm512_cmp_ps_mask(blk.acc[j][0], vmax, _CMP_EQ_OQ) |
                              (static_cast<uint32_t>(_mm512_cmp_ps_mask(blk.acc[j][1], vmax, _CMP_EQ_OQ)) << 16);
          m.row_best[local[j]] = row_best;
          m.row_arg[local[j]] = col0 + c + __builtin_ctz(eq);
        }
      }
      if (cols_beaten != 0) {
        update_columns(blk, 0, m0, index, m.col_best + c, m.col_arg + c);
        update_columns(blk, 1, m1, index, m.col_best + c + kVectorFloats, m.col_arg + c + kVectorFloats);
      }
    }
  }
}

}  // namespace xfeat
