// Bilinear resize with explicit ratios (see f32_resize_bilinear_scaled__generic, the
// specification): NEON fp32, 4 output columns per vector. Bit-exact with the generic kernel as GCC
// builds it for aarch64 (tolerance note in kernels_neon.h).
//
// Layout as the generic kernel: in is c x in_h x in_w, out is c x out_h x out_w; the taps are the
// same function (runtime/kernels/resize_bilinear_taps.h).
// Separable, in the generic kernel's order: a source row is first interpolated along x into a
// stack row (top = l0 * x0 + l1 * x1), then two such rows are blended into an output row (out =
// l0y * top + l1y * bottom, 4 columns per vmulq + vfmaq). The last two interpolated rows are kept,
// so each source row is interpolated once per channel and chunk (an upsample by 2 interpolates half
// as many rows as it writes; the generic kernel interpolates two per output row). A row range
// starts with no row kept: the same interpolations, so the same bits, whatever the range.
// Gather along x, per group of 4 output columns: when the group's taps lie in 8 consecutive source
// columns inside the row (always for a ratio below 2: every XFeat resize, but near the row's end),
// one 8-float window is loaded and two table lookups (vqtbl2q_u8, byte indices precomputed per
// group) pick the x0 and x1 lanes; otherwise 8 lane loads.
// Rounding: the generic kernel is compiled with GCC's default -ffp-contract=fast, which fuses the
// first product of each two-term sum: top = fma(l0, x0, l1 * x1), out = fma(l0y, top, l1y * bottom).
// Here the same with vfmaq_f32 after vmulq_f32; this file is built with -ffp-contract=off
// (runtime/kernels/CMakeLists.txt) so the compiler fuses nothing else.
// Tails: a chunk's last group replicates its last column's taps into the missing lanes (computed
// into the stack row, not stored); output rows end with 2- and 1-float stores, so nothing past a
// row's out_w columns is written, and no source read leaves the source row.
#include <arm_neon.h>

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/resize_bilinear_taps.h"

namespace xfeat::kernels {
namespace {

constexpr int kLanes = 4;
// Output columns per tap table and the rows whose taps are computed at once: the tables stay on the
// stack (under 7 KiB) whatever the size.
constexpr int kColumnChunk = 128;
constexpr int kGroups = kColumnChunk / kLanes;
constexpr int kRowBlock = 128;
// Source columns one window gather reads: two q registers, the 32-byte table of vqtbl2q_u8.
constexpr int kWindow = 8;
// ColumnGroup::window of a group gathered with lane loads.
constexpr int kLaneGather = -1;

// Taps of 4 output columns.
struct alignas(16) ColumnGroup {
  uint8_t index0[16], index1[16];  // window gather: bytes of lane k's x0 / x1 in the window
  float l0[kLanes], l1[kLanes];
  int32_t i0[kLanes], i1[kLanes];  // lane gather: source columns
  int32_t window;                  // first source column of the window, or kLaneGather
};

// The groups of output columns [x_begin, x_begin + x_count); returns how many.
int column_groups(int x_begin, int x_count, int in_w, float ratio_x, ColumnGroup* groups) {
  const int count = (x_count + kLanes - 1) / kLanes;
  for (int g = 0; g < count; ++g) {
    ColumnGroup& group = groups[g];
    for (int k = 0; k < kLanes; ++k) {
      const int x = x_begin + std::min(g * kLanes + k, x_count - 1);
      const ResizeTap tap = resize_bilinear_tap(x, in_w, ratio_x);
      group.i0[k] = tap.i0;
      group.i1[k] = tap.i1;
      group.l0[k] = tap.l0;
      group.l1[k] = tap.l1;
    }
    const int first = *std::min_element(group.i0, group.i0 + kLanes);
    const int last = *std::max_element(group.i1, group.i1 + kLanes);
    group.window = last - first < kWindow && first + kWindow <= in_w ? first : kLaneGather;
    for (int k = 0; k < kLanes; ++k)
      for (int b = 0; b < 4; ++b) {  // window bytes are 4 per float, little-endian lanes
        group.index0[4 * k + b] = static_cast<uint8_t>(4 * (group.i0[k] - first) + b);
        group.index1[4 * k + b] = static_cast<uint8_t>(4 * (group.i1[k] - first) + b);
      }
  }
  return count;
}

// One source row interpolated along x into `along_x` (4 floats per group, the padding lanes too).
void interpolate_row(const float* row, const ColumnGroup* groups, int group_count, float* along_x) {
  for (int g = 0; g < group_count; ++g) {
    const ColumnGroup& group = groups[g];
    float32x4_t vx0, vx1;
    if (group.window != kLaneGather) {
      const uint8x16x2_t vwindow = vld1q_u8_x2(reinterpret_cast<const uint8_t*>(row + group.window));
      vx0 = vreinterpretq_f32_u8(vqtbl2q_u8(vwindow, vld1q_u8(group.index0)));
      vx1 = vreinterpretq_f32_u8(vqtbl2q_u8(vwindow, vld1q_u8(group.index1)));
    } else {
      vx0 = vld1q_dup_f32(row + group.i0[0]);
      vx0 = vld1q_lane_f32(row + group.i0[1], vx0, 1);
      vx0 = vld1q_lane_f32(row + group.i0[2], vx0, 2);
      vx0 = vld1q_lane_f32(row + group.i0[3], vx0, 3);
      vx1 = vld1q_dup_f32(row + group.i1[0]);
      vx1 = vld1q_lane_f32(row + group.i1[1], vx1, 1);
      vx1 = vld1q_lane_f32(row + group.i1[2], vx1, 2);
      vx1 = vld1q_lane_f32(row + group.i1[3], vx1, 3);
    }
    // fma(l0, x0, l1 * x1): the generic kernel's contraction.
    const float32x4_t vtop = vfmaq_f32(vmulq_f32(vld1q_f32(group.l1), vx1), vld1q_f32(group.l0), vx0);
    vst1q_f32(along_x + g * kLanes, vtop);
  }
}

// out = fma(l0y, top, l1y * bottom) for `count` columns.
inline float32x4_t blend(float32x4_t vtop, float32x4_t vbottom, float32x4_t vl0, float32x4_t vl1) {
  return vfmaq_f32(vmulq_f32(vl1, vbottom), vl0, vtop);
}

void blend_rows(const float* top, const float* bottom, float l0, float l1, int count, float* out) {
  const float32x4_t vl0 = vdupq_n_f32(l0), vl1 = vdupq_n_f32(l1);
  int x = 0;
  for (; x + 2 * kLanes <= count; x += 2 * kLanes) {
    const float32x4_t vout0123 = blend(vld1q_f32(top + x), vld1q_f32(bottom + x), vl0, vl1);
    const float32x4_t vout4567 = blend(vld1q_f32(top + x + 4), vld1q_f32(bottom + x + 4), vl0, vl1);
    vst1q_f32(out + x, vout0123);
    vst1q_f32(out + x + 4, vout4567);
  }
  if (x + kLanes <= count) {
    vst1q_f32(out + x, blend(vld1q_f32(top + x), vld1q_f32(bottom + x), vl0, vl1));
    x += kLanes;
  }
  if (x < count) {  // 1-3 columns; top and bottom hold the whole group
    float32x4_t vout = blend(vld1q_f32(top + x), vld1q_f32(bottom + x), vl0, vl1);
    if (count - x >= 2) {
      vst1_f32(out + x, vget_low_f32(vout));
      vout = vextq_f32(vout, vout, 2);
      x += 2;
    }
    if (x < count) vst1q_lane_f32(out + x, vout, 0);
  }
}

}  // namespace

void f32_resize_bilinear_scaled__neon_x4(int c, int in_h, int in_w, const float* in, int out_h, int out_w,
                                         float ratio_y, float ratio_x, float* out, int row_begin, int row_end) {
  assert(resize_bilinear_args_valid(c, in_h, in_w, in, out_h, out_w, ratio_y, ratio_x, out));
  assert(0 <= row_begin && row_begin <= row_end && row_end <= out_h);
  ColumnGroup groups[kGroups];
  ResizeTap rows[kRowBlock];
  alignas(16) float along_x[2][kColumnChunk];  // the last two interpolated source rows

  for (int x_begin = 0; x_begin < out_w; x_begin += kColumnChunk) {
    const int x_count = std::min(kColumnChunk, out_w - x_begin);
    const int group_count = column_groups(x_begin, x_count, in_w, ratio_x, groups);
    for (int y_begin = row_begin; y_begin < row_end; y_begin += kRowBlock) {
      const int y_count = std::min(kRowBlock, row_end - y_begin);
      for (int i = 0; i < y_count; ++i) rows[i] = resize_bilinear_tap(y_begin + i, in_h, ratio_y);
      for (int ch = 0; ch < c; ++ch) {
        const float* src = in + static_cast<size_t>(ch) * in_h * in_w;
        float* dst = out + (static_cast<size_t>(ch) * out_h + y_begin) * out_w + x_begin;
        int held[2] = {-1, -1};  // source row in along_x[s], -1: none
        // The slot holding source row `r`, interpolating it first if neither does; `keep`: the
        // slot that must not be overwritten (it holds the other row of this output row).
        auto slot_of = [&](int r, int keep) {
          if (held[0] == r) return 0;
          if (held[1] == r) return 1;
          const int s = keep == 0 ? 1 : 0;
          interpolate_row(src + static_cast<size_t>(r) * in_w, groups, group_count, along_x[s]);
          held[s] = r;
          return s;
        };
        for (int i = 0; i < y_count; ++i, dst += out_w) {
          const ResizeTap& row = rows[i];
          // i1 is the row after i0 or i0 itself; keep whichever slot already holds i1.
          const int s0 = slot_of(row.i0, held[0] == row.i1 ? 0 : 1);
          const int s1 = row.i1 == row.i0 ? s0 : slot_of(row.i1, s0);
          blend_rows(along_x[s0], along_x[s1], row.l0, row.l1, x_count, dst);
        }
      }
    }
  }
}

}  // namespace xfeat::kernels
