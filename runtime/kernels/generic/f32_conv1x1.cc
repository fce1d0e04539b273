// 1x1 convolution (a GEMM: out[oc][p] = bias[oc] + sum_ic weights[oc][ic] * in[ic][p]), bias and
// clamp fused. The specification for every optimised conv1x1 kernel.
//
// Layout: in is in_c x pixels, out is out_c x pixels, weights [out_c][in_c].
// Loop order: a block of kOutputBlock output channels shares each load of an input channel row;
// the output rows accumulate in place over input channels with an inner loop over contiguous
// pixels, which GCC -O3 vectorises.
#include "runtime/kernels/generic/kernels.h"

#include <algorithm>
#include <cassert>

namespace xfeat::kernels {
namespace {

constexpr int kOutputBlock = 4;

template <int block>
// `count` pixels of every channel; channels are `plane` floats apart.
void conv1x1_block(int in_c, size_t plane, int count, const float* __restrict in, const float* __restrict weights,
                   const float* __restrict bias, float* __restrict out, float out_min, float out_max) {
  const int pixels = count;
  float* __restrict row[block];
  for (int j = 0; j < block; ++j) {
    row[j] = out + j * plane;
    for (int p = 0; p < pixels; ++p) row[j][p] = bias[j];
  }
  for (int ic = 0; ic < in_c; ++ic) {
    const float* __restrict src = in + ic * plane;
    float k[block];
    for (int j = 0; j < block; ++j) k[j] = weights[j * in_c + ic];
    for (int p = 0; p < pixels; ++p) {
      for (int j = 0; j < block; ++j) row[j][p] += k[j] * src[p];
    }
  }
  for (int j = 0; j < block; ++j) {
    for (int p = 0; p < pixels; ++p) row[j][p] = std::min(std::max(row[j][p], out_min), out_max);
  }
}

}  // namespace

void f32_conv1x1__generic(int in_c, int pixels, const float* in, int out_c, const float* weights,
                          const float* bias, float* out, float out_min, float out_max, int pixel_begin,
                          int pixel_end) {
  assert(in_c > 0 && pixels > 0 && out_c > 0);
  assert(0 <= pixel_begin && pixel_begin <= pixel_end && pixel_end <= pixels);
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr);
  assert(!(out_min > out_max));
  // out accumulates in place, so it must not overlap the input it reads.
  assert(out + static_cast<size_t>(out_c) * pixels <= in || in + static_cast<size_t>(in_c) * pixels <= out);

  const size_t plane = static_cast<size_t>(pixels);
  const int count = pixel_end - pixel_begin;
  if (count == 0) return;
  in += pixel_begin;
  out += pixel_begin;
  int oc = 0;
  for (; oc + kOutputBlock <= out_c; oc += kOutputBlock) {
    conv1x1_block<kOutputBlock>(in_c, plane, count, in, weights + static_cast<size_t>(oc) * in_c, bias + oc,
                                out + oc * plane, out_min, out_max);
  }
  for (; oc < out_c; ++oc) {
    conv1x1_block<1>(in_c, plane, count, in, weights + static_cast<size_t>(oc) * in_c, bias + oc, out + oc * plane,
                     out_min, out_max);
  }
}

}  // namespace xfeat::kernels
