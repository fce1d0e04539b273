// Per-pixel L2 normalisation across channels (see f32_l2norm_channels__generic, the specification),
// 16 pixels per iteration: their sums of squares stay in registers over all channels instead of a
// buffer in memory. The same fused multiply-adds in the same channel order as GCC makes of the
// generic loop (-ffp-contract=fast, kernels_neon.h), the same square root and true division, so
// bit-exact. out may alias in.
#include <arm_neon.h>

#include <algorithm>
#include <cassert>
#include <cmath>

#include "runtime/kernels/arm/kernels_neon.h"

namespace xfeat::kernels {
namespace {

constexpr float kMinNorm = 1e-12f;  // F.normalize's default eps
constexpr int kPixelsPerStep = 16;

}  // namespace

void f32_l2norm_channels__neon_x16(int c, int pixels, const float* in, float* out, int pixel_begin, int pixel_end) {
  assert(c > 0 && pixels > 0);
  assert(0 <= pixel_begin && pixel_begin <= pixel_end && pixel_end <= pixels);
  assert(in != nullptr && out != nullptr);
  const float32x4_t min_norm = vdupq_n_f32(kMinNorm);
  int p = pixel_begin;
  for (; p + kPixelsPerStep <= pixel_end; p += kPixelsPerStep) {
    float32x4x4_t norm = {{vdupq_n_f32(0.0f), vdupq_n_f32(0.0f), vdupq_n_f32(0.0f), vdupq_n_f32(0.0f)}};
    for (int ch = 0; ch < c; ++ch) {
      const float32x4x4_t x = vld1q_f32_x4(in + static_cast<size_t>(ch) * pixels + p);
      for (int i = 0; i < 4; ++i) norm.val[i] = vfmaq_f32(norm.val[i], x.val[i], x.val[i]);
    }
    for (int i = 0; i < 4; ++i) norm.val[i] = vmaxq_f32(vsqrtq_f32(norm.val[i]), min_norm);
    for (int ch = 0; ch < c; ++ch) {
      const size_t at = static_cast<size_t>(ch) * pixels + p;
      float32x4x4_t x = vld1q_f32_x4(in + at);
      for (int i = 0; i < 4; ++i) x.val[i] = vdivq_f32(x.val[i], norm.val[i]);
      vst1q_f32_x4(out + at, x);
    }
  }
  for (; p < pixel_end; ++p) {
    float norm = 0.0f;
    for (int ch = 0; ch < c; ++ch) {
      const float x = in[static_cast<size_t>(ch) * pixels + p];
      norm = std::fma(x, x, norm);
    }
    norm = std::max(std::sqrt(norm), kMinNorm);
    for (int ch = 0; ch < c; ++ch) {
      const size_t at = static_cast<size_t>(ch) * pixels + p;
      out[at] = in[at] / norm;
    }
  }
}

}  // namespace xfeat::kernels
