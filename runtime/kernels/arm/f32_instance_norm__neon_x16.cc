// Instance normalisation of whole planes (see f32_instance_norm__generic, the specification): the
// NEON passes in the order the graph runs them when it splits a plane (kernels.h), so a split and
// an unsplit plane get the same bits.
#include <cassert>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/generic/kernels.h"

namespace xfeat::kernels {

void f32_instance_norm__neon_x16(int c, int pixels, const float* in, float* out, float eps) {
  assert(c > 0 && pixels > 0);
  assert(in != nullptr && out != nullptr);
  assert(eps >= 0.0f);
  const int blocks = instance_norm_blocks(pixels);
  // instance_norm_total's sum, one block at a time (no array of partials).
  auto total = [&](const float* src, const double* mean) {
    double sum = 0.0;
    for (int b = 0; b < blocks; ++b) {
      double partial;
      f32_instance_norm_partials__neon_x16(pixels, src, mean, b, b + 1, &partial);
      sum += partial;
    }
    return sum;
  };
  for (int ch = 0; ch < c; ++ch) {
    const float* src = in + static_cast<size_t>(ch) * pixels;
    float* dst = out + static_cast<size_t>(ch) * pixels;
    const double mean = total(src, nullptr) / pixels;
    const double inv_std = instance_norm_inv_std(total(src, &mean), pixels, eps);
    // Written last, so out may alias in.
    f32_instance_norm_apply__neon_x16(src, mean, inv_std, dst, 0, pixels);
  }
}

}  // namespace xfeat::kernels
