// Bicubic sampling of an interleaved (HWC) map (see sample_bicubic_hwc, runtime/postprocess/
// grid_sample.h): NEON fp32, 4 channels per q register. Bit-exact with the scalar sampler, hence
// with the PyTorch reference.
//
// The 4x4 taps and their weights come from bicubic_taps, the scalar sampler's own code. Each
// channel then goes through the scalar sampler's operations in its order, 4 channels per
// instruction: vfmaq_f32 exactly where it calls std::fma, vmulq_f32 and vaddq_f32 (each rounded)
// elsewhere; this file is built with -ffp-contract=off like the rest of xfeat_postprocess
// (runtime/postprocess/CMakeLists.txt), so the compiler fuses none of those.
//   row    = fma(cx0, v0, cx1 * v1) + cx2 * v2 + cx3 * v3             (per tap row, along x)
//   result = fma(cy3, r3, fma(cy2, r2, fma(cy1, r1, cy0 * r0)))       (along y)
// Tails: channels past the last multiple of 4 run the scalar interpolation (bicubic_interpolate).
#include "runtime/postprocess/arm/grid_sample_neon.h"

#include <arm_neon.h>

#include <cassert>

#include "runtime/postprocess/grid_sample.h"

namespace xfeat {
namespace {

constexpr int kLanes = 4;

// One tap row along x, 4 channels from `c`.
inline float32x4_t interpolate_row(const float* const tap[4], int c, const float32x4_t vcx[4]) {
  float32x4_t vrow = vfmaq_f32(vmulq_f32(vcx[1], vld1q_f32(tap[1] + c)), vcx[0], vld1q_f32(tap[0] + c));
  vrow = vaddq_f32(vrow, vmulq_f32(vcx[2], vld1q_f32(tap[2] + c)));
  return vaddq_f32(vrow, vmulq_f32(vcx[3], vld1q_f32(tap[3] + c)));
}

}  // namespace

void sample_bicubic_hwc__neon(const float* map, int channels, int w, int h, float gx, float gy, const float* zeros,
                              float* out) {
  assert(out);
  const BicubicTaps taps = bicubic_taps(map, channels, w, h, gx, gy, zeros);
  float32x4_t vcx[4], vcy[4];
  for (int k = 0; k < 4; ++k) {
    vcx[k] = vdupq_n_f32(taps.coeff_x[k]);
    vcy[k] = vdupq_n_f32(taps.coeff_y[k]);
  }
  int c = 0;
  for (; c + kLanes <= channels; c += kLanes) {
    const float32x4_t vrow0 = interpolate_row(taps.tap[0], c, vcx);
    const float32x4_t vrow1 = interpolate_row(taps.tap[1], c, vcx);
    const float32x4_t vrow2 = interpolate_row(taps.tap[2], c, vcx);
    const float32x4_t vrow3 = interpolate_row(taps.tap[3], c, vcx);
    float32x4_t vout = vmulq_f32(vcy[0], vrow0);
    vout = vfmaq_f32(vout, vcy[1], vrow1);
    vout = vfmaq_f32(vout, vcy[2], vrow2);
    vout = vfmaq_f32(vout, vcy[3], vrow3);
    vst1q_f32(out + c, vout);
  }
  if (c < channels) bicubic_interpolate(taps, c, channels, out);
}

}  // namespace xfeat
