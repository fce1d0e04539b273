// Instance normalisation without affine parameters, F.instance_norm(eps): per channel,
// (x - mean) / sqrt(var + eps) with the biased variance. The specification for every optimised
// instance_norm kernel.
//
// Mean and variance are two passes accumulated in double (a 170k-pixel frame plane loses digits in
// a float sum), each a sum of per-block sums (kInstanceNormBlock pixels, so threads can share the
// passes with the same bits: kernels.h), and the normalisation itself is done in double then
// rounded once. torch computes
// its statistics in float, so results agree to ~1 ulp, not bit for bit.
#include "runtime/kernels/generic/kernels.h"

#include <cassert>
#include <cmath>

namespace xfeat::kernels {

void f32_instance_norm_partials__generic(int pixels, const float* in, const double* mean, int block_begin,
                                         int block_end, double* partials) {
  instance_norm_partials_blocks(pixels, in, mean, block_begin, block_end, partials,
                                [](const float* x, int count, const double* m) {
                                  double sum = 0.0;
                                  if (m == nullptr) {
                                    for (int p = 0; p < count; ++p) sum += x[p];
                                  } else {
                                    for (int p = 0; p < count; ++p) {
                                      const double d = x[p] - *m;
                                      sum += d * d;
                                    }
                                  }
                                  return sum;
                                });
}

double instance_norm_total(int blocks, const double* partials) {
  double total = 0.0;
  for (int b = 0; b < blocks; ++b) total += partials[b];
  return total;
}

double instance_norm_inv_std(double squares, int pixels, float eps) {
  assert(eps >= 0.0f);
  return 1.0 / std::sqrt(squares / pixels + static_cast<double>(eps));
}

void f32_instance_norm_apply__generic(const float* in, double mean, double inv_std, float* out, int pixel_begin,
                                      int pixel_end) {
  assert(in != nullptr && out != nullptr && pixel_begin <= pixel_end);
  for (int p = pixel_begin; p < pixel_end; ++p) out[p] = static_cast<float>((in[p] - mean) * inv_std);
}

void instance_norm_planes(int c, int pixels, const float* in, float* out, float eps, InstanceNormPartialsFn partials,
                          InstanceNormApplyFn apply) {
  assert(c > 0 && pixels > 0);
  assert(in != nullptr && out != nullptr);
  assert(eps >= 0.0f);
  const int blocks = instance_norm_blocks(pixels);
  // instance_norm_total's sum, one block at a time (no array of partials).
  auto total = [&](const float* src, const double* mean) {
    double sum = 0.0;
    for (int b = 0; b < blocks; ++b) {
      double partial;
      partials(pixels, src, mean, b, b + 1, &partial);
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
    apply(src, mean, inv_std, dst, 0, pixels);
  }
}

void f32_instance_norm__generic(int c, int pixels, const float* in, float* out, float eps) {
  instance_norm_planes(c, pixels, in, out, eps, f32_instance_norm_partials__generic, f32_instance_norm_apply__generic);
}

}  // namespace xfeat::kernels
