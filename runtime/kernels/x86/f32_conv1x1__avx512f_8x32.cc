// 1x1 convolution (a GEMM: out[oc][p] = bias[oc] + sum_ic w[oc][ic] * in[ic][p]), bias and clamp
// fused: AVX-512F fp32, 8 output channels x 32 pixels per register tile (avx512_conv_tiles.h,
// rows = input channels read in place). Mirrors f32_conv1x1__generic, the specification;
// tolerance in kernels_avx512.h.
//
// Layout: in is in_c x pixels, out is out_c x pixels; weights and bias packed
// WeightLayout::kOutputBlocked8 (weight_layout.h): [ceil(out_c/8)][in_c][8].
#include <algorithm>
#include <cassert>

#include "runtime/kernels/x86/avx512_conv_tiles.h"
#include "runtime/kernels/x86/kernels_avx512.h"

namespace xfeat::kernels {

void f32_conv1x1__avx512f_8x32(int in_c, int pixels, const float* in, int out_c, const float* weights,
                            const float* bias, float* out, float out_min, float out_max, int pixel_begin,
                            int pixel_end) {
  assert(in_c > 0 && pixels > 0 && out_c > 0);
  assert(0 <= pixel_begin && pixel_begin <= pixel_end && pixel_end <= pixels);
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr);
  assert(!(out_min > out_max));
  avx512::ConvTiles<1> p;
  p.in = in;
  p.span = static_cast<size_t>(pixels);
  p.rows = in_c;
  p.offsets[0] = 0;
  p.weights = weights;
  p.block_stride = static_cast<size_t>(in_c) * avx512::kTileRows;
  p.bias = bias;
  p.out_c = out_c;
  p.out = out;
  p.plane = static_cast<size_t>(pixels);
  p.first = p.last = true;
  p.out_min = out_min;
  p.out_max = out_max;
  // One tile column at a time over every output channel: its in_c x 32 input slice stays in L1.
  for (int x = pixel_begin; x < pixel_end; x += avx512::kTileCols)
    avx512::conv_tiles(p, x, std::min(x + avx512::kTileCols, pixel_end));
}

}  // namespace xfeat::kernels
