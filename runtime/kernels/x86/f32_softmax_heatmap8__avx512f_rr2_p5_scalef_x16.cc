// Keypoint heatmap from the 65 keypoint logits per 8x8 cell: AVX-512F fp32, 16 cells per iteration.
// Mirrors f32_softmax_heatmap8__generic (the specification): softmax over the 65 channels with the
// maximum subtracted, dustbin (channel 64) dropped, probability k of cell (y, x) written to pixel
// (y*8 + k/8, x*8 + k%8), each e / sum a division. Tolerance in kernels_avx512.h.
//
// Layout: logits 65 x h x w (CHW), heat (8h) x (8w).
// The 16 lanes are 16 horizontally adjacent cells, so every channel is one contiguous load (masked
// for the last 1-15 cells of a row: missing lanes read zero logits and are never stored). Pass 1
// takes the maximum, pass 2 computes e = exp(l - max) into a stack block and sums it in ascending
// channel order (as the generic kernel), pass 3 divides by the sum and zips each heat row's 8
// probabilities x 16 cells into the cells' 8-pixel runs (three rounds of zips, 8 stores).
// exp: XNNPACK's rr2_p5 constants with AVX-512's scalef: n = round(x / ln2), t = x - n*ln2 in two
// steps (ln2 split in hi and lo), exp(t) by a degree-5 minimax polynomial on |t| <= ln2/2, scaled
// by 2^n (scalef: subnormal results and 0 below the float range, as std::exp).
#include <immintrin.h>

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "runtime/kernels/x86/kernels_avx512.h"

namespace xfeat::kernels {
namespace {

constexpr int kCell = 8;
constexpr int kBins = kCell * kCell;  // channel kBins is the "no keypoint" dustbin
constexpr int kChannels = kBins + 1;
constexpr int kLanes = 16;

inline __m512 exp_rr2_p5(__m512 vx) {
  const __m512 vlog2e = _mm512_set1_ps(0x1.715476p+0f);
  const __m512 vminus_ln2_hi = _mm512_set1_ps(-0x1.62E400p-1f);
  const __m512 vminus_ln2_lo = _mm512_set1_ps(-0x1.7F7D1Cp-20f);
  const __m512 vc5 = _mm512_set1_ps(0x1.0F9F9Cp-7f);
  const __m512 vc4 = _mm512_set1_ps(0x1.573A1Ap-5f);
  const __m512 vc3 = _mm512_set1_ps(0x1.555A80p-3f);
  const __m512 vc2 = _mm512_set1_ps(0x1.FFFDC6p-2f);
  const __m512 vc1 = _mm512_set1_ps(0x1.FFFFF6p-1f);
  const __m512 vone = _mm512_set1_ps(1.0f);
  const __m512 vn = _mm512_roundscale_ps(_mm512_mul_ps(vx, vlog2e), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m512 vt = _mm512_fmadd_ps(vn, vminus_ln2_hi, vx);
  vt = _mm512_fmadd_ps(vn, vminus_ln2_lo, vt);
  __m512 vp = _mm512_fmadd_ps(vc5, vt, vc4);
  vp = _mm512_fmadd_ps(vp, vt, vc3);
  vp = _mm512_fmadd_ps(vp, vt, vc2);
  vp = _mm512_fmadd_ps(vp, vt, vc1);
  vp = _mm512_fmadd_ps(vp, vt, vone);  // exp(t)
  return _mm512_scalef_ps(vp, vn);
}

// Interleaves two runs of lanes: out[2k] = a[k], out[2k + 1] = b[k], over n vectors each (2n out).
// Function-local index constants: a -mavx512f TU may run none at static initialisation.
template <int N>
inline void zip(const __m512 (&a)[N], const __m512 (&b)[N], __m512 (&out)[2 * N]) {
  const __m512i lo = _mm512_setr_epi32(0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
  const __m512i hi = _mm512_setr_epi32(8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31);
  for (int q = 0; q < N; ++q) {
    out[2 * q] = _mm512_permutex2var_ps(a[q], lo, b[q]);
    out[2 * q + 1] = _mm512_permutex2var_ps(a[q], hi, b[q]);
  }
}

// n (1..16) cells: channel k of lane c at cells[k * plane + c]; their 8x8 probability blocks go to
// heat (pixel (r, c*8 + i) at heat[r * heat_w + c*8 + i]).
void cells_x16(const float* cells, size_t plane, float* heat, size_t heat_w, int n) {
  const __mmask16 in_mask = static_cast<__mmask16>(n >= kLanes ? 0xffff : (1u << n) - 1);
  __m512 vmax = _mm512_maskz_loadu_ps(in_mask, cells);
  for (int k = 1; k < kChannels; ++k) vmax = _mm512_max_ps(vmax, _mm512_maskz_loadu_ps(in_mask, cells + k * plane));

  alignas(64) float e[kBins][kLanes];
  __m512 vsum = _mm512_setzero_ps();
  for (int k = 0; k < kChannels; ++k) {
    const __m512 ve = exp_rr2_p5(_mm512_sub_ps(_mm512_maskz_loadu_ps(in_mask, cells + k * plane), vmax));
    if (k < kBins) _mm512_store_ps(e[k], ve);
    vsum = _mm512_add_ps(vsum, ve);
  }

  // Heat floats 16q .. 16q + 15 of a row are cells 2q, 2q + 1.
  __mmask16 out_mask[kCell];
  for (int q = 0; q < kCell; ++q) {
    const int floats = kCell * n - kLanes * q;
    out_mask[q] = static_cast<__mmask16>(floats >= kLanes ? 0xffff : floats <= 0 ? 0 : (1u << floats) - 1);
  }
  for (int r = 0; r < kCell; ++r) {
    __m512 p[kCell];  // p[i]: probability r*8 + i of each cell
    for (int i = 0; i < kCell; ++i) p[i] = _mm512_div_ps(_mm512_load_ps(e[r * kCell + i]), vsum);
    // Three zips take index i's bits high to low, so float 8c + i of the row is p[i][c].
    __m512 s1[4][2], s2[2][4], s3[8];
    for (int i = 0; i < 4; ++i) zip<1>({p[i]}, {p[i + 4]}, s1[i]);
    for (int i = 0; i < 2; ++i) zip<2>(s1[i], s1[i + 2], s2[i]);
    zip<4>(s2[0], s2[1], s3);
    float* row = heat + r * heat_w;
    for (int q = 0; q < kCell; ++q) _mm512_mask_storeu_ps(row + q * kLanes, out_mask[q], s3[q]);
  }
}

}  // namespace

void f32_softmax_heatmap8__avx512f_rr2_p5_scalef_x16(int h, int w, const float* logits, float* heat, int row_begin,
                                                     int row_end) {
  assert(h > 0 && w > 0);
  assert(logits != nullptr && heat != nullptr);
  assert(0 <= row_begin && row_begin <= row_end && row_end <= h);
  const size_t plane = static_cast<size_t>(h) * w;
  const size_t heat_w = static_cast<size_t>(w) * kCell;
  for (int y = row_begin; y < row_end; ++y) {
    const float* row = logits + static_cast<size_t>(y) * w;
    float* heat_row = heat + static_cast<size_t>(y) * kCell * heat_w;
    for (int x = 0; x < w; x += kLanes) cells_x16(row + x, plane, heat_row + x * kCell, heat_w, std::min(kLanes, w - x));
  }
}

}  // namespace xfeat::kernels
