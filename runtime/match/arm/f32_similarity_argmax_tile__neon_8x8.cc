// Fused similarity + argmax tile (see runtime/match/f32_similarity_argmax_tile.h): NEON fp32, 8
// descriptor rows x 8 columns per register tile (16 q accumulators).
//
// The similarities are those of f32_similarity_tile__neon_4x16, bit for bit: each is a chain of
// fused multiply-adds from 0 in ascending k (so this kernel's maxima are exactly
// fold_similarity_maxima of that tile's output, which the tests check).
// Per 4 dimensions: 8 q loads of a (one per row), 8 of b_t (2 per dimension), then 64 fmla by
// lane; loads are grouped ahead of the fmlas because an in-order A53 issues a load behind a
// long-latency fmla late.
// The fold is nearly free: a running maximum only changes a few times along a row or column
// (about ln n times for unrelated descriptors), so each block first checks, with max and compare
// only, whether any of its similarities beats a row's or a column's best; only then does it
// update that side exactly (first index on ties).
// Tails: rows past the last multiple of 8 alias the last valid row (same values, which never beat
// themselves); the last 1-7 columns are computed on the 8 columns of b_t's padding and masked to
// -inf, so they change nothing (see the header for the padding the caller provides).
#include <arm_neon.h>

#include <cassert>
#include <cmath>
#include <cstddef>

#include "xfeat/features.h"
#include "runtime/match/arm/f32_similarity_tile_neon.h"

namespace xfeat {
namespace {

constexpr int kRows = 8;
constexpr int kCols = 8;
static_assert(kDescriptorDim % 4 == 0, "dimensions are consumed 4 at a time");

struct Block {
  float32x4_t acc[kRows][2];  // [row][columns 0-3, 4-7]
};

inline void dot_8x8(const float* const a[kRows], const float* b_t, size_t b_t_stride, Block* out) {
  float32x4_t acc[kRows][2];
#pragma GCC unroll 8
  for (int j = 0; j < kRows; ++j) acc[j][0] = acc[j][1] = vdupq_n_f32(0.0f);
  for (int k = 0; k < kDescriptorDim; k += 4) {
    float32x4_t va[kRows], vb[4][2];
#pragma GCC unroll 8
    for (int j = 0; j < kRows; ++j) va[j] = vld1q_f32(a[j] + k);
#pragma GCC unroll 4
    for (int d = 0; d < 4; ++d) {
      const float* b = b_t + static_cast<size_t>(k + d) * b_t_stride;
      vb[d][0] = vld1q_f32(b);
      vb[d][1] = vld1q_f32(b + 4);
    }
#define XFEAT_DIM(d)                                               \
  _Pragma("GCC unroll 8") for (int j = 0; j < kRows; ++j) {        \
    acc[j][0] = vfmaq_laneq_f32(acc[j][0], vb[d][0], va[j], d);    \
    acc[j][1] = vfmaq_laneq_f32(acc[j][1], vb[d][1], va[j], d);    \
  }
    XFEAT_DIM(0)
    XFEAT_DIM(1)
    XFEAT_DIM(2)
    XFEAT_DIM(3)
#undef XFEAT_DIM
  }
#pragma GCC unroll 8
  for (int j = 0; j < kRows; ++j) out->acc[j][0] = acc[j][0], out->acc[j][1] = acc[j][1];
}

// Row j's best is beaten somewhere in the block: its new best is the block's maximum, at the first
// column that holds it.
inline void update_row(const float32x4_t v[2], float row_max, int32_t col0, float* best, int32_t* arg) {
  const float32x4_t vmax = vdupq_n_f32(row_max);
  const uint16x8_t eq = vcombine_u16(vmovn_u32(vceqq_f32(v[0], vmax)), vmovn_u32(vceqq_f32(v[1], vmax)));
  const uint64_t lanes = vget_lane_u64(vreinterpret_u64_u8(vmovn_u16(eq)), 0);  // a byte per column
  *best = row_max;
  *arg = col0 + __builtin_ctzll(lanes) / 8;
}

// Columns [4h, 4h + 4) of the block: rows in ascending order, a strictly greater one wins.
inline void update_columns(const Block& blk, int h, const int32_t row_index[kRows], float* col_best,
                           int32_t* col_arg) {
  float32x4_t best = vld1q_f32(col_best);
  int32x4_t arg = vld1q_s32(col_arg);
#pragma GCC unroll 8
  for (int j = 0; j < kRows; ++j) {
    const uint32x4_t gt = vcgtq_f32(blk.acc[j][h], best);
    best = vbslq_f32(gt, blk.acc[j][h], best);
    arg = vbslq_s32(gt, vdupq_n_s32(row_index[j]), arg);
  }
  vst1q_f32(col_best, best);
  vst1q_s32(col_arg, arg);
}

}  // namespace

void f32_similarity_argmax_tile__neon_8x8(const float* a, int rows, int row0, const float* b_t, int b_t_stride,
                                          int cols, int col0, const SimilarityMaxima& m) {
  assert(rows > 0 && cols > 0 && cols <= b_t_stride);
  const float32x4_t lowest = vdupq_n_f32(-INFINITY);
  for (int r = 0; r < rows; r += kRows) {
    const float* ar[kRows];
    int local[kRows];       // tile row of each register row (past the last: the last)
    int32_t index[kRows];   // its matrix row
    for (int j = 0; j < kRows; ++j) {
      local[j] = r + j < rows ? r + j : rows - 1;
      ar[j] = a + static_cast<size_t>(local[j]) * kDescriptorDim;
      index[j] = row0 + local[j];
    }
    for (int c = 0; c < cols; c += kCols) {
      Block blk;
      dot_8x8(ar, b_t + c, static_cast<size_t>(b_t_stride), &blk);
      if (cols - c < kCols) {  // the tail: columns past cols lose every comparison
        const int32x4_t lane = {0, 1, 2, 3};
        const uint32x4_t keep0 = vcltq_s32(lane, vdupq_n_s32(cols - c));
        const uint32x4_t keep1 = vcltq_s32(lane, vdupq_n_s32(cols - c - 4));
        for (int j = 0; j < kRows; ++j) {
          blk.acc[j][0] = vbslq_f32(keep0, blk.acc[j][0], lowest);
          blk.acc[j][1] = vbslq_f32(keep1, blk.acc[j][1], lowest);
        }
      }
      // Which side changes: any row maximum above its best, any column maximum above its best.
      float32x4_t row_max[kRows];
      uint32x4_t rows_beaten = vdupq_n_u32(0);
      float32x4_t col_max0 = blk.acc[0][0], col_max1 = blk.acc[0][1];
#pragma GCC unroll 8
      for (int j = 0; j < kRows; ++j) {
        row_max[j] = vmaxq_f32(blk.acc[j][0], blk.acc[j][1]);
        rows_beaten = vorrq_u32(rows_beaten, vcgtq_f32(row_max[j], vld1q_dup_f32(m.row_best + local[j])));
        if (j > 0) col_max0 = vmaxq_f32(col_max0, blk.acc[j][0]), col_max1 = vmaxq_f32(col_max1, blk.acc[j][1]);
      }
      const uint32x4_t cols_beaten = vorrq_u32(vcgtq_f32(col_max0, vld1q_f32(m.col_best + c)),
                                               vcgtq_f32(col_max1, vld1q_f32(m.col_best + c + 4)));
      if (vmaxvq_u32(rows_beaten) != 0) {
        for (int j = 0; j < kRows; ++j) {  // ascending rows: an aliased row never beats itself
          const float row_best = vmaxvq_f32(row_max[j]);
          if (row_best > m.row_best[local[j]])
            update_row(blk.acc[j], row_best, col0 + c, m.row_best + local[j], m.row_arg + local[j]);
        }
      }
      if (vmaxvq_u32(cols_beaten) != 0) {
        update_columns(blk, 0, index, m.col_best + c, m.col_arg + c);
        update_columns(blk, 1, index, m.col_best + c + 4, m.col_arg + c + 4);
      }
    }
  }
}

}  // namespace xfeat
