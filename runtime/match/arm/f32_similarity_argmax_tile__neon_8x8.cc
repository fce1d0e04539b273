// Fused similarity + argmax tile (see runtime/match/f32_similarity_argmax_tile.h): NEON fp32, 8
// descriptor rows x 8 columns per register tile (16 q accumulators).
//
// The similarities are those of f32_similarity_tile__neon_4x16, bit for bit: each is a chain of
// fused multiply-adds from 0 in ascending k (so this kernel's maxima are exactly
// fold_similarity_maxima of that tile's output, which the tests check).
// Per 4 dimensions: 8 q loads of a (one per row), 8 of b_t (2 per dimension), then 64 fmla by
// lane, in assembly (dot_8x8) so that the loads stay grouped ahead of the fmlas.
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
static_assert(kDescriptorDim % 4 == 0 && kDescriptorDim > 0, "dimensions are consumed 4 at a time");

struct Block {
  float32x4_t acc[kRows][2];  // [row][columns 0-3, 4-7]
};

constexpr size_t kRowBytes = kDescriptorDim * sizeof(float);  // of a

// The 8x8 block of similarities, written out in assembly: GCC interleaves the loads with the fmla
// (and adds register moves to fit 32 live q registers), and an in-order A53 issues a load behind a
// long-latency fmla late. Per 4 dimensions: a's 8 rows (v0-v7) and b_t's 4 rows (v8-v15) loaded
// first, then the 64 fmla into acc[j][h] = v(16 + 2j + h): 90 estimated cycles a step, not 109.
// A loop, not 16 steps unrolled: QEMU cuts a long run of fmla into blocks at arbitrary points, and
// a53cycles costs each as a loop of its own (112 cycles a step).
// Operands: %[a0]..%[a7] the rows, %[k] the byte offset into them, %[b0]..%[b3] b_t's rows k..k+3,
// %[step] 4 rows of b_t in bytes, %[end] the bytes of a row.
#define XFEAT_DIM(bl, bh, d)                                                                             \
  "fmla v16.4s, " bl ".4s, v0.s[" d "]\n fmla v17.4s, " bh ".4s, v0.s[" d "]\n"                         \
  "fmla v18.4s, " bl ".4s, v1.s[" d "]\n fmla v19.4s, " bh ".4s, v1.s[" d "]\n"                         \
  "fmla v20.4s, " bl ".4s, v2.s[" d "]\n fmla v21.4s, " bh ".4s, v2.s[" d "]\n"                         \
  "fmla v22.4s, " bl ".4s, v3.s[" d "]\n fmla v23.4s, " bh ".4s, v3.s[" d "]\n"                         \
  "fmla v24.4s, " bl ".4s, v4.s[" d "]\n fmla v25.4s, " bh ".4s, v4.s[" d "]\n"                         \
  "fmla v26.4s, " bl ".4s, v5.s[" d "]\n fmla v27.4s, " bh ".4s, v5.s[" d "]\n"                         \
  "fmla v28.4s, " bl ".4s, v6.s[" d "]\n fmla v29.4s, " bh ".4s, v6.s[" d "]\n"                         \
  "fmla v30.4s, " bl ".4s, v7.s[" d "]\n fmla v31.4s, " bh ".4s, v7.s[" d "]\n"
#define XFEAT_DOT_8X8                                                                                    \
  "movi v16.16b, #0\n movi v17.16b, #0\n movi v18.16b, #0\n movi v19.16b, #0\n"                          \
  "movi v20.16b, #0\n movi v21.16b, #0\n movi v22.16b, #0\n movi v23.16b, #0\n"                          \
  "movi v24.16b, #0\n movi v25.16b, #0\n movi v26.16b, #0\n movi v27.16b, #0\n"                          \
  "movi v28.16b, #0\n movi v29.16b, #0\n movi v30.16b, #0\n movi v31.16b, #0\n"                          \
  "1:\n"                                                                                                 \
  "ldr q0, [%[a0], %[k]]\n ldr q1, [%[a1], %[k]]\n ldr q2, [%[a2], %[k]]\n ldr q3, [%[a3], %[k]]\n"     \
  "ldr q4, [%[a4], %[k]]\n ldr q5, [%[a5], %[k]]\n ldr q6, [%[a6], %[k]]\n ldr q7, [%[a7], %[k]]\n"     \
  "ldp q8, q9, [%[b0]]\n ldp q10, q11, [%[b1]]\n ldp q12, q13, [%[b2]]\n ldp q14, q15, [%[b3]]\n"       \
  "add %[k], %[k], #16\n add %[b0], %[b0], %[step]\n add %[b1], %[b1], %[step]\n"                       \
  "add %[b2], %[b2], %[step]\n add %[b3], %[b3], %[step]\n"                                              \
  XFEAT_DIM("v8", "v9", "0") XFEAT_DIM("v10", "v11", "1") XFEAT_DIM("v12", "v13", "2")                  \
  XFEAT_DIM("v14", "v15", "3")                                                                           \
  "cmp %[k], %[end]\n b.ne 1b\n"
#define XFEAT_STORE_BLOCK                                                                                \
  "stp q16, q17, [%[out], #0]\n stp q18, q19, [%[out], #32]\n stp q20, q21, [%[out], #64]\n"           \
  "stp q22, q23, [%[out], #96]\n stp q24, q25, [%[out], #128]\n stp q26, q27, [%[out], #160]\n"        \
  "stp q28, q29, [%[out], #192]\n stp q30, q31, [%[out], #224]\n"
#define XFEAT_DOT_OPERANDS [k] "+r"(k), [b0] "+r"(b0), [b1] "+r"(b1), [b2] "+r"(b2), [b3] "+r"(b3)
#define XFEAT_DOT_INPUTS                                                                                 \
  [a0] "r"(a[0]), [a1] "r"(a[1]), [a2] "r"(a[2]), [a3] "r"(a[3]), [a4] "r"(a[4]), [a5] "r"(a[5]),      \
  [a6] "r"(a[6]), [a7] "r"(a[7]), [step] "r"(step), [end] "r"(kRowBytes), [out] "r"(out->acc)
#define XFEAT_VECTOR_CLOBBERS                                                                            \
  "cc", "memory", "v0", "v1", "v2", "v3", "v4", "v5", "v6", "v7", "v8", "v9", "v10", "v11", "v12", "v13", \
  "v14", "v15", "v16", "v17", "v18", "v19", "v20", "v21", "v22", "v23", "v24", "v25", "v26", "v27", "v28", \
  "v29", "v30", "v31"

// The block into *out.
inline void dot_8x8(const float* const a[kRows], const float* b_t, size_t b_t_stride, Block* out) {
  const float *b0 = b_t, *b1 = b0 + b_t_stride, *b2 = b1 + b_t_stride, *b3 = b2 + b_t_stride;
  const size_t step = 4 * b_t_stride * sizeof(float);
  size_t k = 0;
  asm volatile(XFEAT_DOT_8X8 XFEAT_STORE_BLOCK : XFEAT_DOT_OPERANDS : XFEAT_DOT_INPUTS : XFEAT_VECTOR_CLOBBERS);
}

// Which sides of a block beat their bests.
struct Beats {
  bool rows, cols;
};

// The block, checked before it leaves the registers: whether some row's maximum beats that row's
// best (row_best: 8 floats), whether some column's maximum beats its best (col_best: 8 floats).
// Only a block that beats something is stored to *out. Row maxima by pairwise max (fmaxp: 4
// rows' maxima in one register), column maxima by a tree, the two interleaved: 66 estimated
// cycles, not 104.
inline Beats dot_8x8_beats(const float* const a[kRows], const float* b_t, size_t b_t_stride, const float* row_best,
                          const float* col_best, Block* out) {
  const float *b0 = b_t, *b1 = b0 + b_t_stride, *b2 = b1 + b_t_stride, *b3 = b2 + b_t_stride;
  const size_t step = 4 * b_t_stride * sizeof(float);
  size_t k = 0;
  uint64_t rows, cols;  // a 16-bit lane mask per row or column quarter
  asm volatile(
      XFEAT_DOT_8X8
      "ldp q8, q9, [%[row_best]]\n"
      "fmax v0.4s, v16.4s, v17.4s\n fmax v1.4s, v18.4s, v19.4s\n fmax v2.4s, v20.4s, v21.4s\n"
      "fmax v3.4s, v22.4s, v23.4s\n fmax v4.4s, v24.4s, v25.4s\n fmax v5.4s, v26.4s, v27.4s\n"
      "fmax v6.4s, v28.4s, v29.4s\n fmax v7.4s, v30.4s, v31.4s\n"
      "fmax v10.4s, v16.4s, v18.4s\n fmax v11.4s, v20.4s, v22.4s\n"
      "fmax v12.4s, v24.4s, v26.4s\n fmax v13.4s, v28.4s, v30.4s\n"
      "fmaxp v0.4s, v0.4s, v1.4s\n fmaxp v2.4s, v2.4s, v3.4s\n fmaxp v4.4s, v4.4s, v5.4s\n"
      "fmaxp v6.4s, v6.4s, v7.4s\n"
      "fmax v1.4s, v17.4s, v19.4s\n fmax v3.4s, v21.4s, v23.4s\n"
      "fmax v5.4s, v25.4s, v27.4s\n fmax v7.4s, v29.4s, v31.4s\n"
      "fmax v10.4s, v10.4s, v11.4s\n fmax v12.4s, v12.4s, v13.4s\n"
      "fmaxp v0.4s, v0.4s, v2.4s\n fmaxp v4.4s, v4.4s, v6.4s\n"  // rows 0-3, rows 4-7
      "fmax v1.4s, v1.4s, v3.4s\n fmax v5.4s, v5.4s, v7.4s\n"
      "ldp q14, q15, [%[col_best]]\n"
      "fmax v10.4s, v10.4s, v12.4s\n fmax v1.4s, v1.4s, v5.4s\n"  // columns 0-3, columns 4-7
      "fcmgt v0.4s, v0.4s, v8.4s\n fcmgt v4.4s, v4.4s, v9.4s\n"
      "fcmgt v10.4s, v10.4s, v14.4s\n fcmgt v1.4s, v1.4s, v15.4s\n"
      "orr v0.16b, v0.16b, v4.16b\n orr v10.16b, v10.16b, v1.16b\n"
      "xtn v0.4h, v0.4s\n xtn v10.4h, v10.4s\n fmov %[rows], d0\n fmov %[cols], d10\n"
      "orr x16, %[rows], %[cols]\n cbz x16, 2f\n"
      XFEAT_STORE_BLOCK
      "2:\n"
      : XFEAT_DOT_OPERANDS, [rows] "=&r"(rows), [cols] "=&r"(cols)
      : XFEAT_DOT_INPUTS, [row_best] "r"(row_best), [col_best] "r"(col_best)
      : XFEAT_VECTOR_CLOBBERS, "x16");
  return Beats{rows != 0, cols != 0};
}

#undef XFEAT_DIM
#undef XFEAT_DOT_8X8
#undef XFEAT_STORE_BLOCK
#undef XFEAT_DOT_OPERANDS
#undef XFEAT_DOT_INPUTS
#undef XFEAT_VECTOR_CLOBBERS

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

// The last 1-7 columns: the block with the columns past them at -inf (they lose every comparison),
// and dot_8x8_beats' check of it.
inline Beats tail_beats(const float* const a[kRows], const float* b_t, size_t b_t_stride, int cols,
                           const float* row_best, const float* col_best, Block* blk) {
  dot_8x8(a, b_t, b_t_stride, blk);
  const float32x4_t lowest = vdupq_n_f32(-INFINITY);
  const int32x4_t lane = {0, 1, 2, 3};
  const uint32x4_t keep0 = vcltq_s32(lane, vdupq_n_s32(cols));
  const uint32x4_t keep1 = vcltq_s32(lane, vdupq_n_s32(cols - 4));
  uint32x4_t rows_beaten = vdupq_n_u32(0);
  for (int j = 0; j < kRows; ++j) {
    blk->acc[j][0] = vbslq_f32(keep0, blk->acc[j][0], lowest);
    blk->acc[j][1] = vbslq_f32(keep1, blk->acc[j][1], lowest);
    rows_beaten = vorrq_u32(rows_beaten, vcgtq_f32(vmaxq_f32(blk->acc[j][0], blk->acc[j][1]), vdupq_n_f32(row_best[j])));
  }
  float32x4_t col_max0 = blk->acc[0][0], col_max1 = blk->acc[0][1];
  for (int j = 1; j < kRows; ++j) col_max0 = vmaxq_f32(col_max0, blk->acc[j][0]), col_max1 = vmaxq_f32(col_max1, blk->acc[j][1]);
  const uint32x4_t cols_beaten = vorrq_u32(vcgtq_f32(col_max0, vld1q_f32(col_best)), vcgtq_f32(col_max1, vld1q_f32(col_best + 4)));
  return Beats{vmaxvq_u32(rows_beaten) != 0, vmaxvq_u32(cols_beaten) != 0};
}

}  // namespace

void f32_similarity_argmax_tile__neon_8x8(const float* a, int rows, int row0, const float* b_t, int b_t_stride,
                                          int cols, int col0, const SimilarityMaxima& m) {
  assert(rows > 0 && cols > 0 && cols <= b_t_stride);
  for (int r = 0; r < rows; r += kRows) {
    const float* ar[kRows];
    int local[kRows];       // tile row of each register row (past the last: the last)
    int32_t index[kRows];   // its matrix row
    for (int j = 0; j < kRows; ++j) {
      local[j] = r + j < rows ? r + j : rows - 1;
      ar[j] = a + static_cast<size_t>(local[j]) * kDescriptorDim;
      index[j] = row0 + local[j];
    }
    float band_best[kRows];  // m.row_best of the register rows, for dot_8x8_beats
    const auto load_band_best = [&] {
      for (int j = 0; j < kRows; ++j) band_best[j] = m.row_best[local[j]];
    };
    load_band_best();
    for (int c = 0; c < cols; c += kCols) {
      Block blk;
      const Beats beats =
          cols - c >= kCols
              ? dot_8x8_beats(ar, b_t + c, static_cast<size_t>(b_t_stride), band_best, m.col_best + c, &blk)
              : tail_beats(ar, b_t + c, static_cast<size_t>(b_t_stride), cols - c, band_best, m.col_best + c, &blk);
      if (beats.rows) {
        for (int j = 0; j < kRows; ++j) {  // ascending rows: an aliased row never beats itself
          const float row_best = vmaxvq_f32(vmaxq_f32(blk.acc[j][0], blk.acc[j][1]));
          if (row_best > m.row_best[local[j]])
            update_row(blk.acc[j], row_best, col0 + c, m.row_best + local[j], m.row_arg + local[j]);
        }
        load_band_best();
      }
      if (beats.cols) {
        update_columns(blk, 0, index, m.col_best + c, m.col_arg + c);
        update_columns(blk, 1, index, m.col_best + c + 4, m.col_arg + c + 4);
      }
    }
  }
}

}  // namespace xfeat
