// Similarity tile (see runtime/match/f32_similarity_tile.h): NEON fp32, 4 descriptor rows x 16
// columns per register tile. Mirrors f32_similarity_tile__generic, the specification.
//
// Layout as the generic kernel: a is rows x 64 (row-major), b_t is 64 rows of `cols` floats,
// b_t_stride apart; sim rows are sim_stride apart.
// Per 4 descriptor dimensions: one 4-float load of each of the 4 rows of a, then per dimension one
// 16-float load of b_t and 16 fmla by lane (lane = dimension); the 4x16 tile stays in 16 q
// registers over all 64 dimensions, summed in ascending k as the generic kernel.
// Tolerance: |neon - generic| <= 4 * FLT_EPSILON * sqrt(64) * sum_k |a_k * b_k| (the NEON kernel
// fuses the multiply-adds, the generic one rounds each product).
// Tails: rows past the last multiple of 4 alias the last valid row (same values, stored in
// descending order); columns past the last multiple of 16 run 4 at a time, and the last 1-3 with
// lane loads and stores, so nothing past `cols` is read or written.
#include "runtime/match/arm/f32_similarity_tile_neon.h"

#include <arm_neon.h>

#include <cassert>
#include <cstddef>

#include "xfeat/features.h"

namespace xfeat {
namespace {

constexpr int kRows = 4;
constexpr int kCols = 16;
static_assert(kDescriptorDim % 4 == 0, "dimensions are consumed 4 at a time");

// 4 rows x 16 columns.
void tile_4x16(const float* const a[kRows], const float* b_t, size_t b_t_stride, float* const c[kRows]) {
  float32x4_t vacc0x0 = vdupq_n_f32(0.0f), vacc0x1 = vacc0x0, vacc0x2 = vacc0x0, vacc0x3 = vacc0x0;
  float32x4_t vacc1x0 = vacc0x0, vacc1x1 = vacc0x0, vacc1x2 = vacc0x0, vacc1x3 = vacc0x0;
  float32x4_t vacc2x0 = vacc0x0, vacc2x1 = vacc0x0, vacc2x2 = vacc0x0, vacc2x3 = vacc0x0;
  float32x4_t vacc3x0 = vacc0x0, vacc3x1 = vacc0x0, vacc3x2 = vacc0x0, vacc3x3 = vacc0x0;
  for (int k = 0; k < kDescriptorDim; k += 4) {
    const float32x4_t va0 = vld1q_f32(a[0] + k);
    const float32x4_t va1 = vld1q_f32(a[1] + k);
    const float32x4_t va2 = vld1q_f32(a[2] + k);
    const float32x4_t va3 = vld1q_f32(a[3] + k);
    const float* b = b_t + static_cast<size_t>(k) * b_t_stride;
#define XFEAT_SIM_DIM(lane)                                     \
  {                                                             \
    const float32x4x4_t vb = vld1q_f32_x4(b);                   \
    b += b_t_stride;                                            \
    vacc0x0 = vfmaq_laneq_f32(vacc0x0, vb.val[0], va0, lane);   \
    vacc0x1 = vfmaq_laneq_f32(vacc0x1, vb.val[1], va0, lane);   \
    vacc0x2 = vfmaq_laneq_f32(vacc0x2, vb.val[2], va0, lane);   \
    vacc0x3 = vfmaq_laneq_f32(vacc0x3, vb.val[3], va0, lane);   \
    vacc1x0 = vfmaq_laneq_f32(vacc1x0, vb.val[0], va1, lane);   \
    vacc1x1 = vfmaq_laneq_f32(vacc1x1, vb.val[1], va1, lane);   \
    vacc1x2 = vfmaq_laneq_f32(vacc1x2, vb.val[2], va1, lane);   \
    vacc1x3 = vfmaq_laneq_f32(vacc1x3, vb.val[3], va1, lane);   \
    vacc2x0 = vfmaq_laneq_f32(vacc2x0, vb.val[0], va2, lane);   \
    vacc2x1 = vfmaq_laneq_f32(vacc2x1, vb.val[1], va2, lane);   \
    vacc2x2 = vfmaq_laneq_f32(vacc2x2, vb.val[2], va2, lane);   \
    vacc2x3 = vfmaq_laneq_f32(vacc2x3, vb.val[3], va2, lane);   \
    vacc3x0 = vfmaq_laneq_f32(vacc3x0, vb.val[0], va3, lane);   \
    vacc3x1 = vfmaq_laneq_f32(vacc3x1, vb.val[1], va3, lane);   \
    vacc3x2 = vfmaq_laneq_f32(vacc3x2, vb.val[2], va3, lane);   \
    vacc3x3 = vfmaq_laneq_f32(vacc3x3, vb.val[3], va3, lane);   \
  }
    XFEAT_SIM_DIM(0)
    XFEAT_SIM_DIM(1)
    XFEAT_SIM_DIM(2)
    XFEAT_SIM_DIM(3)
#undef XFEAT_SIM_DIM
  }
  // Descending rows: aliased rows carry the same values as the row they alias.
  vst1q_f32_x4(c[3], {vacc3x0, vacc3x1, vacc3x2, vacc3x3});
  vst1q_f32_x4(c[2], {vacc2x0, vacc2x1, vacc2x2, vacc2x3});
  vst1q_f32_x4(c[1], {vacc1x0, vacc1x1, vacc1x2, vacc1x3});
  vst1q_f32_x4(c[0], {vacc0x0, vacc0x1, vacc0x2, vacc0x3});
}

// Loads the first n (1..4) floats at p; lanes past n are zero.
inline float32x4_t load_partial(const float* p, int n) {
  if (n == 4) return vld1q_f32(p);
  float32x4_t v = vdupq_n_f32(0.0f);
  v = vld1q_lane_f32(p, v, 0);
  if (n > 1) v = vld1q_lane_f32(p + 1, v, 1);
  if (n > 2) v = vld1q_lane_f32(p + 2, v, 2);
  return v;
}

inline void store_partial(float* p, float32x4_t v, int n) {
  if (n == 4) {
    vst1q_f32(p, v);
    return;
  }
  vst1q_lane_f32(p, v, 0);
  if (n > 1) vst1q_lane_f32(p + 1, v, 1);
  if (n > 2) vst1q_lane_f32(p + 2, v, 2);
}

// 4 rows x n (1..4) columns.
void tile_4x4(const float* const a[kRows], const float* b_t, size_t b_t_stride, int n, float* const c[kRows]) {
  float32x4_t vacc0 = vdupq_n_f32(0.0f), vacc1 = vacc0, vacc2 = vacc0, vacc3 = vacc0;
  for (int k = 0; k < kDescriptorDim; k += 4) {
    const float32x4_t va0 = vld1q_f32(a[0] + k);
    const float32x4_t va1 = vld1q_f32(a[1] + k);
    const float32x4_t va2 = vld1q_f32(a[2] + k);
    const float32x4_t va3 = vld1q_f32(a[3] + k);
    const float* b = b_t + static_cast<size_t>(k) * b_t_stride;
#define XFEAT_SIM_DIM(lane)                               \
  {                                                       \
    const float32x4_t vb = load_partial(b, n);            \
    b += b_t_stride;                                      \
    vacc0 = vfmaq_laneq_f32(vacc0, vb, va0, lane);        \
    vacc1 = vfmaq_laneq_f32(vacc1, vb, va1, lane);        \
    vacc2 = vfmaq_laneq_f32(vacc2, vb, va2, lane);        \
    vacc3 = vfmaq_laneq_f32(vacc3, vb, va3, lane);        \
  }
    XFEAT_SIM_DIM(0)
    XFEAT_SIM_DIM(1)
    XFEAT_SIM_DIM(2)
    XFEAT_SIM_DIM(3)
#undef XFEAT_SIM_DIM
  }
  store_partial(c[3], vacc3, n);
  store_partial(c[2], vacc2, n);
  store_partial(c[1], vacc1, n);
  store_partial(c[0], vacc0, n);
}

}  // namespace

void f32_similarity_tile__neon_4x16(const float* a, int rows, const float* b_t, int b_t_stride, int cols, float* sim,
                                    int sim_stride) {
  assert(rows > 0 && cols > 0);
  assert(cols <= b_t_stride && cols <= sim_stride);
  assert(a != nullptr && b_t != nullptr && sim != nullptr);

  for (int r = 0; r < rows; r += kRows) {
    const float* ar[kRows];
    float* cr[kRows];
    for (int j = 0; j < kRows; ++j) {
      const int row = r + j < rows ? r + j : rows - 1;  // alias past the last row
      ar[j] = a + static_cast<size_t>(row) * kDescriptorDim;
      cr[j] = sim + static_cast<size_t>(row) * sim_stride;
    }
    int c = 0;
    for (; c + kCols <= cols; c += kCols) {
      float* const cc[kRows] = {cr[0] + c, cr[1] + c, cr[2] + c, cr[3] + c};
      tile_4x16(ar, b_t + c, b_t_stride, cc);
    }
    for (; c < cols; c += 4) {
      float* const cc[kRows] = {cr[0] + c, cr[1] + c, cr[2] + c, cr[3] + c};
      tile_4x4(ar, b_t + c, b_t_stride, cols - c < 4 ? cols - c : 4, cc);
    }
  }
}

}  // namespace xfeat
