// Instance norm's normalisation (see f32_instance_norm_apply__generic, the specification), 32
// pixels per iteration (four independent chains of double operations, to cover their latency):
// the same double subtraction and multiplication, rounded once, so bit-exact. The last 1-31
// pixels run the same with masked loads and stores.
#include <immintrin.h>

#include <algorithm>
#include <cassert>

#include "runtime/kernels/x86/kernels_avx512.h"

namespace xfeat::kernels {

void f32_instance_norm_apply__avx512f_x32(const float* in, double mean, double inv_std, float* out, int pixel_begin,
                                          int pixel_end) {
  assert(in != nullptr && out != nullptr && pixel_begin <= pixel_end);
  const __m512d mean8 = _mm512_set1_pd(mean), inv_std8 = _mm512_set1_pd(inv_std);
  auto half = [&](__m256 x) {
    return _mm512_cvtpd_ps(_mm512_mul_pd(_mm512_sub_pd(_mm512_cvtps_pd(x), mean8), inv_std8));
  };
  // 16 pixels as two halves of 8 doubles (AVX-512F alone: the halves through the pd casts).
  auto normalise = [&](__m512 x) {
    const __m256 lo = half(_mm512_castps512_ps256(x));
    const __m256 hi = half(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(x), 1)));
    return _mm512_castpd_ps(_mm512_insertf64x4(_mm512_castps_pd(_mm512_castps256_ps512(lo)), _mm256_castps_pd(hi), 1));
  };
  int p = pixel_begin;
  for (; p + 32 <= pixel_end; p += 32) {
    _mm512_storeu_ps(out + p, normalise(_mm512_loadu_ps(in + p)));
    _mm512_storeu_ps(out + p + 16, normalise(_mm512_loadu_ps(in + p + 16)));
  }
  for (; p < pixel_end; p += 16) {
    const __mmask16 m = static_cast<__mmask16>((1u << std::min(16, pixel_end - p)) - 1);
    _mm512_mask_storeu_ps(out + p, m, normalise(_mm512_maskz_loadu_ps(m, in + p)));
  }
}

}  // namespace xfeat::kernels
