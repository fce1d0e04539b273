// Instance norm block sums (see f32_instance_norm_partials__generic, the specification): 16 pixels
// per iteration widened to double, in eight float64x2 accumulators so that consecutive adds do not
// wait on each other (the generic kernel's single chain of double adds runs at the A53's FP
// latency). Each block is still summed on its own, so the sums do not depend on the split; they
// differ from the generic ones only in the order of a block's double additions (kernels_neon.h).
#include <arm_neon.h>

#include <cassert>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/generic/kernels.h"

namespace xfeat::kernels {
namespace {

// The block's sum of x, or of (x - mean)^2 when kSquares.
template <bool kSquares>
double block_sum(const float* in, int count, double mean) {
  const float64x2_t mean2 = vdupq_n_f64(mean);
  float64x2_t acc[8];  // one per float64x2 of a 16-pixel step
  for (float64x2_t& a : acc) a = vdupq_n_f64(0.0);
  auto accumulate = [&](float64x2_t& a, float64x2_t x) {
    if constexpr (kSquares) {
      const float64x2_t d = vsubq_f64(x, mean2);
      a = vfmaq_f64(a, d, d);
    } else {
      a = vaddq_f64(a, x);
    }
  };
  int p = 0;
  for (; p + 16 <= count; p += 16) {
    for (int q = 0; q < 4; ++q) {
      const float32x4_t x = vld1q_f32(in + p + 4 * q);
      accumulate(acc[2 * q], vcvt_f64_f32(vget_low_f32(x)));
      accumulate(acc[2 * q + 1], vcvt_high_f64_f32(x));
    }
  }
  const float64x2_t sum4 = vaddq_f64(vaddq_f64(acc[0], acc[1]), vaddq_f64(acc[2], acc[3]));
  const float64x2_t sum8 = vaddq_f64(vaddq_f64(acc[4], acc[5]), vaddq_f64(acc[6], acc[7]));
  double sum = vaddvq_f64(vaddq_f64(sum4, sum8));
  for (; p < count; ++p) {
    const double x = in[p];
    sum += kSquares ? (x - mean) * (x - mean) : x;
  }
  return sum;
}

}  // namespace

void f32_instance_norm_partials__neon_x16(int pixels, const float* in, const double* mean, int block_begin,
                                          int block_end, double* partials) {
  instance_norm_partials_blocks(pixels, in, mean, block_begin, block_end, partials,
                                [](const float* x, int count, const double* m) {
                                  return m == nullptr ? block_sum<false>(x, count, 0.0) : block_sum<true>(x, count, *m);
                                });
}

}  // namespace xfeat::kernels
