// Instance normalisation without affine parameters, F.instance_norm(eps): per channel,
// (x - mean) / sqrt(var + eps) with the biased variance. The specification for every optimised
// instance_norm kernel.
//
// Mean and variance are two passes accumulated in double (a 170k-pixel frame plane loses digits in
// a float sum), and the normalisation itself is done in double then rounded once. torch computes
// its statistics in float, so results agree to ~1 ulp, not bit for bit.
#include "runtime/kernels/generic/kernels.h"

#include <cassert>
#include <cmath>

namespace xfeat::kernels {

void f32_instance_norm__generic(int c, int pixels, const float* in, float* out, float eps) {
  assert(c > 0 && pixels > 0);
  assert(in != nullptr && out != nullptr);
  assert(eps >= 0.0f);
  for (int ch = 0; ch < c; ++ch) {
    const float* src = in + static_cast<size_t>(ch) * pixels;
    float* dst = out + static_cast<size_t>(ch) * pixels;
    double sum = 0.0;
    for (int p = 0; p < pixels; ++p) sum += src[p];
    const double mean = sum / pixels;
    double squares = 0.0;
    for (int p = 0; p < pixels; ++p) {
      const double d = src[p] - mean;
      squares += d * d;
    }
    const double variance = squares / pixels;
    const double inv_std = 1.0 / std::sqrt(variance + static_cast<double>(eps));
    // Written last, so out may alias in.
    for (int p = 0; p < pixels; ++p) dst[p] = static_cast<float>((src[p] - mean) * inv_std);
  }
}

}  // namespace xfeat::kernels
