// Instance norm block sums (see f32_instance_norm_partials__generic, the specification): 32 pixels
// per iteration widened to double, in four zmm accumulators of 8 doubles so that consecutive adds
// do not wait on each other (the generic kernel's single chain of double adds runs at the FP add
// latency). Each block is still summed on its own, so the sums do not depend on the split; they
// differ from the generic ones in the order of a block's double additions and in the fused
// (x - mean)^2 (kernels_avx512.h).
#include <immintrin.h>

#include <cassert>

#include "runtime/kernels/generic/kernels.h"
#include "runtime/kernels/x86/kernels_avx512.h"

namespace xfeat::kernels {
namespace {

// The block's sum of x, or of (x - mean)^2 when kSquares.
template <bool kSquares>
double block_sum(const float* in, int count, double mean) {
  const __m512d mean8 = _mm512_set1_pd(mean);
  __m512d acc[4];  // one per 8 pixels of a 32-pixel step
  for (__m512d& a : acc) a = _mm512_setzero_pd();
  auto accumulate = [&](__m512d& a, __m256 x) {
    const __m512d v = _mm512_cvtps_pd(x);
    if constexpr (kSquares) {
      const __m512d d = _mm512_sub_pd(v, mean8);
      a = _mm512_fmadd_pd(d, d, a);
    } else {
      a = _mm512_add_pd(a, v);
    }
  };
  int p = 0;
  for (; p + 32 <= count; p += 32) {
    for (int q = 0; q < 4; ++q) accumulate(acc[q], _mm256_loadu_ps(in + p + 8 * q));  // AVX: implied by AVX-512F
  }
  double sum = _mm512_reduce_add_pd(_mm512_add_pd(_mm512_add_pd(acc[0], acc[1]), _mm512_add_pd(acc[2], acc[3])));
  for (; p < count; ++p) {
    const double x = in[p];
    sum += kSquares ? (x - mean) * (x - mean) : x;
  }
  return sum;
}

}  // namespace

void f32_instance_norm_partials__avx512f_x32(int pixels, const float* in, const double* mean, int block_begin,
                                             int block_end, double* partials) {
  instance_norm_partials_blocks(pixels, in, mean, block_begin, block_end, partials,
                                [](const float* x, int count, const double* m) {
                                  return m == nullptr ? block_sum<false>(x, count, 0.0) : block_sum<true>(x, count, *m);
                                });
}

}  // namespace xfeat::kernels
