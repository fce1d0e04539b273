// Bilinear resize to an output size (see f32_resize_bilinear__generic, the specification): AVX-512F
// fp32, 16 output columns per vector, ratio = float(in) / out as the generic kernel's. Bit-exact
// with the generic kernel as GCC builds it for x86-64 (no FMA there): the taps are the same
// function (runtime/kernels/resize_bilinear_taps.h) and every output is the generic kernel's
//   top = l0 * x0 + l1 * x1, bottom likewise, out = l0y * top + l1y * bottom
// in separate multiplies and adds (this file is built with -ffp-contract=off).
//
// Layout: in is c x in_h x in_w, out is c x out_h x out_w.
// Gather along x, per group of 16 output columns: when the group's taps lie in 32 consecutive
// source columns (always for a ratio below 2: every XFeat resize), two masked loads of that
// window and two permutes pick the x0 and x1 lanes; otherwise two gathers. Tails: the last group
// of a row repeats its last column's taps and stores only the valid lanes.
#include <immintrin.h>

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "runtime/kernels/resize_bilinear_taps.h"
#include "runtime/kernels/x86/kernels_avx512.h"

namespace xfeat::kernels {
namespace {

constexpr int kLanes = 16;
constexpr int kWindow = 2 * kLanes;  // source columns one window gather reads
// Output columns per tap table: the table stays on the stack whatever the width.
constexpr int kColumnChunk = 256;
constexpr int kGroups = kColumnChunk / kLanes;
constexpr int kGather = -1;  // ColumnGroup::window of a group read by gathers

struct ColumnGroup {
  __m512i i0, i1;  // source columns (gather), or their offsets in the window
  __m512 l0, l1;
  int window;      // first source column of the window, or kGather
  __mmask16 valid;
};

// Lanes l with x + l in [0, end).
__mmask16 lanes_below(int x, int end) {
  const int n = std::clamp(end - x, 0, kLanes);
  return static_cast<__mmask16>(n >= kLanes ? 0xffff : (1u << n) - 1);
}

int column_groups(int x_begin, int x_count, int in_w, float ratio_x, ColumnGroup* groups) {
  const int count = (x_count + kLanes - 1) / kLanes;
  for (int g = 0; g < count; ++g) {
    alignas(64) int i0[kLanes], i1[kLanes];
    alignas(64) float l0[kLanes], l1[kLanes];
    const int first = g * kLanes;
    for (int k = 0; k < kLanes; ++k) {
      const ResizeTap t = resize_bilinear_tap(x_begin + std::min(first + k, x_count - 1), in_w, ratio_x);
      i0[k] = t.i0, i1[k] = t.i1, l0[k] = t.l0, l1[k] = t.l1;
    }
    ColumnGroup& group = groups[g];
    const int window = *std::min_element(i0, i0 + kLanes);
    group.window = *std::max_element(i1, i1 + kLanes) - window < kWindow ? window : kGather;
    const int shift = group.window == kGather ? 0 : window;
    for (int k = 0; k < kLanes; ++k) i0[k] -= shift, i1[k] -= shift;
    group.i0 = _mm512_load_si512(i0);
    group.i1 = _mm512_load_si512(i1);
    group.l0 = _mm512_load_ps(l0);
    group.l1 = _mm512_load_ps(l1);
    group.valid = lanes_below(first, x_count);
  }
  return count;
}

// l0 * x0 + l1 * x1 of source row `row` for the group's 16 columns.
inline __m512 interpolate_x(const float* row, int in_w, const ColumnGroup& g) {
  __m512 x0, x1;
  if (g.window != kGather) {
    const float* src = row + g.window;  // masked-off lanes are never read: the window may pass the row's end
    const __m512 a = _mm512_maskz_loadu_ps(lanes_below(g.window, in_w), src);
    const __m512 b = _mm512_maskz_loadu_ps(lanes_below(g.window + kLanes, in_w), src + kLanes);
    x0 = _mm512_permutex2var_ps(a, g.i0, b);
    x1 = _mm512_permutex2var_ps(a, g.i1, b);
  } else {
    x0 = _mm512_i32gather_ps(g.i0, row, sizeof(float));
    x1 = _mm512_i32gather_ps(g.i1, row, sizeof(float));
  }
  return _mm512_add_ps(_mm512_mul_ps(g.l0, x0), _mm512_mul_ps(g.l1, x1));
}

}  // namespace

void f32_resize_bilinear__avx512f_x16(int c, int in_h, int in_w, const float* in, int out_h, int out_w, float* out,
                                      int row_begin, int row_end) {
  const float ratio_y = static_cast<float>(in_h) / out_h, ratio_x = static_cast<float>(in_w) / out_w;
  assert(resize_bilinear_args_valid(c, in_h, in_w, in, out_h, out_w, ratio_y, ratio_x, out));
  assert(0 <= row_begin && row_begin <= row_end && row_end <= out_h);
  const size_t in_plane = static_cast<size_t>(in_h) * in_w;
  const size_t out_plane = static_cast<size_t>(out_h) * out_w;
  ColumnGroup groups[kGroups];
  for (int x_begin = 0; x_begin < out_w; x_begin += kColumnChunk) {
    const int x_count = std::min(kColumnChunk, out_w - x_begin);
    const int n_groups = column_groups(x_begin, x_count, in_w, ratio_x, groups);
    for (int y = row_begin; y < row_end; ++y) {
      const ResizeTap row = resize_bilinear_tap(y, in_h, ratio_y);
      const __m512 l0y = _mm512_set1_ps(row.l0), l1y = _mm512_set1_ps(row.l1);
      for (int ch = 0; ch < c; ++ch) {
        const float* row0 = in + ch * in_plane + static_cast<size_t>(row.i0) * in_w;
        const float* row1 = in + ch * in_plane + static_cast<size_t>(row.i1) * in_w;
        float* dst = out + ch * out_plane + static_cast<size_t>(y) * out_w + x_begin;
        for (int g = 0; g < n_groups; ++g) {
          const __m512 top = interpolate_x(row0, in_w, groups[g]);
          const __m512 bottom = interpolate_x(row1, in_w, groups[g]);
          _mm512_mask_storeu_ps(dst + g * kLanes, groups[g].valid,
                                _mm512_add_ps(_mm512_mul_ps(l0y, top), _mm512_mul_ps(l1y, bottom)));
        }
      }
    }
  }
}

}  // namespace xfeat::kernels
