// Keypoint heatmap from the 65 keypoint logits per 8x8 cell: NEON fp32, 4 cells per iteration.
// Mirrors f32_softmax_heatmap8__generic (the specification): softmax over the 65 channels with the
// maximum subtracted, dustbin (channel 64) dropped, probability k of cell (y, x) written to pixel
// (y*8 + k/8, x*8 + k%8). Tolerance in kernels_neon.h.
//
// Layout: logits 65 x h x w (CHW), heat (8h) x (8w).
// The 4 lanes are 4 horizontally adjacent cells, so every channel is one contiguous load. Pass 1
// takes the maximum, pass 2 computes e = exp(l - max) into a stack block and sums it in ascending
// channel order (as the generic kernel), pass 3 multiplies by 1/sum and transposes each 8x4 block
// (8 probabilities of a heat row x 4 cells) into the 4 cells' 8-pixel runs of that row.
// exp: XNNPACK's rr2_p5 scheme: n = round(x / ln2) by the magic-bias trick, t = x - n*ln2 in two
// steps (ln2 split in hi and lo), exp(t) by a degree-5 minimax polynomial on |t| <= ln2/2, times
// 2^n built in the exponent bits; <= 2 ulp in the range used (x <= 0). x below -87.34 (where 2^n
// would leave the normal range) gives 0.
// Tails: w % 4 cells are gathered into a 4-lane stack block (missing lanes are zero logits) and
// only the valid cells are stored.
#include <arm_neon.h>

#include <cassert>
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"

namespace xfeat::kernels {
namespace {

constexpr int kCell = 8;
constexpr int kBins = kCell * kCell;  // channel kBins is the "no keypoint" dustbin
constexpr int kChannels = kBins + 1;
constexpr int kLanes = 4;

// exp(x) for x <= 0 (see the file comment) of N vectors, each step over all N before the next:
// their dependency chains interleave on the in-order core. Lane by lane the same operations
// whatever N.
template <int N>
inline void exp_rr2_p5(const float32x4_t (&vx)[N], float32x4_t (&vf)[N]) {
  const float32x4_t vlog2e = vdupq_n_f32(0x1.715476p+0f);
  // 1.5 * 2^23 puts round(x * log2e) in the low mantissa bits; the + 127 is the exponent bias.
  const float32x4_t vmagic_bias = vdupq_n_f32(0x1.8000FEp23f);
  const float32x4_t vminus_ln2_hi = vdupq_n_f32(-0x1.62E400p-1f);
  const float32x4_t vminus_ln2_lo = vdupq_n_f32(-0x1.7F7D1Cp-20f);
  const float32x4_t vc5 = vdupq_n_f32(0x1.0F9F9Cp-7f);
  const float32x4_t vc4 = vdupq_n_f32(0x1.573A1Ap-5f);
  const float32x4_t vc3 = vdupq_n_f32(0x1.555A80p-3f);
  const float32x4_t vc2 = vdupq_n_f32(0x1.FFFDC6p-2f);
  const float32x4_t vc1 = vdupq_n_f32(0x1.FFFFF6p-1f);
  // Below this, 2^n is not a normal float: the result is flushed to 0.
  const float32x4_t vdenorm_cutoff = vdupq_n_f32(-0x1.5D589Ep6f);

  float32x4_t vn[N], vs[N], vt[N], vp[N];
  for (int j = 0; j < N; ++j) vn[j] = vfmaq_f32(vmagic_bias, vx[j], vlog2e);
  for (int j = 0; j < N; ++j) vs[j] = vreinterpretq_f32_s32(vshlq_n_s32(vreinterpretq_s32_f32(vn[j]), 23));
  for (int j = 0; j < N; ++j) vn[j] = vsubq_f32(vn[j], vmagic_bias);
  for (int j = 0; j < N; ++j) vt[j] = vfmaq_f32(vx[j], vn[j], vminus_ln2_hi);
  for (int j = 0; j < N; ++j) vt[j] = vfmaq_f32(vt[j], vn[j], vminus_ln2_lo);
  for (int j = 0; j < N; ++j) vp[j] = vfmaq_f32(vc4, vc5, vt[j]);
  for (int j = 0; j < N; ++j) vp[j] = vfmaq_f32(vc3, vp[j], vt[j]);
  for (int j = 0; j < N; ++j) vp[j] = vfmaq_f32(vc2, vp[j], vt[j]);
  for (int j = 0; j < N; ++j) vp[j] = vfmaq_f32(vc1, vp[j], vt[j]);
  for (int j = 0; j < N; ++j) vt[j] = vmulq_f32(vt[j], vs[j]);
  for (int j = 0; j < N; ++j) {
    const float32x4_t vexp = vfmaq_f32(vs[j], vp[j], vt[j]);  // s * (1 + t * p(t))
    vf[j] = vreinterpretq_f32_u32(vbicq_u32(vreinterpretq_u32_f32(vexp), vcltq_f32(vx[j], vdenorm_cutoff)));
  }
}

// 4 cells: channel k of lane c at cells[k * plane + c]; their 8x8 probability blocks go to heat
// (pixel (r, c*8 + i) at heat[r * heat_w + c*8 + i]); only the first n cells are stored.
void cells_x4(const float* cells, size_t plane, float* heat, size_t heat_w, int n) {
  float32x4_t vmax = vld1q_f32(cells);
  for (int k = 1; k < kChannels; ++k) vmax = vmaxq_f32(vmax, vld1q_f32(cells + k * plane));

  alignas(16) float e[kBins][kLanes];
  float32x4_t vsum = vdupq_n_f32(0.0f);
  // Four channels a step (exp_rr2_p5 interleaves them); the sum adds them in channel order.
  constexpr int kStep = 4;
  static_assert(kBins % kStep == 0, "channels in whole steps");
  for (int k = 0; k < kBins; k += kStep) {
    float32x4_t vx[kStep], ve[kStep];
    for (int j = 0; j < kStep; ++j) vx[j] = vsubq_f32(vld1q_f32(cells + (k + j) * plane), vmax);
    exp_rr2_p5(vx, ve);
    for (int j = 0; j < kStep; ++j) {
      vst1q_f32(e[k + j], ve[j]);
      vsum = vaddq_f32(vsum, ve[j]);
    }
  }
  {
    const float32x4_t vx[1] = {vsubq_f32(vld1q_f32(cells + kBins * plane), vmax)};
    float32x4_t ve[1];
    exp_rr2_p5(vx, ve);
    vsum = vaddq_f32(vsum, ve[0]);
  }
  const float32x4_t vscale = vdivq_f32(vdupq_n_f32(1.0f), vsum);

  for (int r = 0; r < kCell; ++r) {
    float* row = heat + r * heat_w;
    for (int half = 0; half < 2; ++half) {
      const float* ek = e[r * kCell + half * 4];
      const float32x4_t v0 = vmulq_f32(vld1q_f32(ek), vscale);
      const float32x4_t v1 = vmulq_f32(vld1q_f32(ek + 4), vscale);
      const float32x4_t v2 = vmulq_f32(vld1q_f32(ek + 8), vscale);
      const float32x4_t v3 = vmulq_f32(vld1q_f32(ek + 12), vscale);
      // 4x4 transpose: lane c of v_i -> lane i of cell c.
      const float64x2_t t01lo = vreinterpretq_f64_f32(vtrn1q_f32(v0, v1));
      const float64x2_t t01hi = vreinterpretq_f64_f32(vtrn2q_f32(v0, v1));
      const float64x2_t t23lo = vreinterpretq_f64_f32(vtrn1q_f32(v2, v3));
      const float64x2_t t23hi = vreinterpretq_f64_f32(vtrn2q_f32(v2, v3));
      float32x4_t cell[kLanes];
      cell[0] = vreinterpretq_f32_f64(vtrn1q_f64(t01lo, t23lo));
      cell[1] = vreinterpretq_f32_f64(vtrn1q_f64(t01hi, t23hi));
      cell[2] = vreinterpretq_f32_f64(vtrn2q_f64(t01lo, t23lo));
      cell[3] = vreinterpretq_f32_f64(vtrn2q_f64(t01hi, t23hi));
      if (n == kLanes) {
        for (int c = 0; c < kLanes; ++c) vst1q_f32(row + c * kCell + half * 4, cell[c]);
      } else {
        for (int c = 0; c < n; ++c) vst1q_f32(row + c * kCell + half * 4, cell[c]);
      }
    }
  }
}

}  // namespace

void f32_softmax_heatmap8__neon_rr2_p5_x4(int h, int w, const float* logits, float* heat, int row_begin,
                                          int row_end) {
  assert(h > 0 && w > 0);
  assert(logits != nullptr && heat != nullptr);
  assert(0 <= row_begin && row_begin <= row_end && row_end <= h);
  const size_t plane = static_cast<size_t>(h) * w;
  const size_t heat_w = static_cast<size_t>(w) * kCell;
  for (int y = row_begin; y < row_end; ++y) {
    const float* row = logits + static_cast<size_t>(y) * w;
    float* heat_row = heat + static_cast<size_t>(y) * kCell * heat_w;
    int x = 0;
    for (; x + kLanes <= w; x += kLanes) cells_x4(row + x, plane, heat_row + x * kCell, heat_w, kLanes);
    if (x < w) {
      alignas(16) float gathered[kChannels][kLanes] = {};
      for (int k = 0; k < kChannels; ++k) {
        for (int c = 0; x + c < w; ++c) gathered[k][c] = row[k * plane + x + c];
      }
      cells_x4(&gathered[0][0], kLanes, heat_row + x * kCell, heat_w, w - x);
    }
  }
}

}  // namespace xfeat::kernels
