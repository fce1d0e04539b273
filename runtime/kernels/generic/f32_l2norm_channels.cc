// Per-pixel L2 normalisation across channels, F.normalize(x, dim=1): v / max(||v||2, 1e-12). The
// specification for every optimised l2norm_channels kernel.
//
// Layout: in and out are c x pixels (out may alias in). Pixels are processed in fixed chunks so the
// sums of squares live in a small stack buffer and the channel loops run over contiguous pixels.
// Sums of squares are float, as in torch's norm; the result is a division, as in torch.
#include "runtime/kernels/generic/kernels.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace xfeat::kernels {
namespace {

constexpr float kMinNorm = 1e-12f;  // F.normalize's default eps
constexpr int kPixelChunk = 64;

}  // namespace

void f32_l2norm_channels__generic(int c, int pixels, const float* in, float* out, int pixel_begin, int pixel_end) {
  assert(c > 0 && pixels > 0);
  assert(0 <= pixel_begin && pixel_begin <= pixel_end && pixel_end <= pixels);
  assert(in != nullptr && out != nullptr);
  float norm[kPixelChunk];
  for (int p_begin = pixel_begin; p_begin < pixel_end; p_begin += kPixelChunk) {
    const int count = std::min(kPixelChunk, pixel_end - p_begin);
    for (int i = 0; i < count; ++i) norm[i] = 0.0f;
    for (int ch = 0; ch < c; ++ch) {
      const float* src = in + static_cast<size_t>(ch) * pixels + p_begin;
      for (int i = 0; i < count; ++i) norm[i] += src[i] * src[i];
    }
    for (int i = 0; i < count; ++i) norm[i] = std::max(std::sqrt(norm[i]), kMinNorm);
    for (int ch = 0; ch < c; ++ch) {
      const float* src = in + static_cast<size_t>(ch) * pixels + p_begin;
      float* dst = out + static_cast<size_t>(ch) * pixels + p_begin;
      for (int i = 0; i < count; ++i) dst[i] = src[i] / norm[i];
    }
  }
}

}  // namespace xfeat::kernels
