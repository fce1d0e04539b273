// 3x3 convolution, stride 1, zero padding 1, bias and clamp fused: AVX-512F fp32, 8 output
// channels x 32 pixels per register tile. Mirrors f32_conv3x3s1p1__generic, the specification;
// tolerance in kernels_avx512.h. Panel and tiles: avx512_conv3x3_rows.h, avx512_conv_tiles.h.
//
// Layout: in is in_c x h x w, out is out_c x h x w (CHW planes); weights and bias packed
// WeightLayout::kOutputBlocked8 (weight_layout.h): [ceil(out_c/8)][in_c][3][3][8].
#include "runtime/kernels/x86/avx512_conv3x3_rows.h"
#include "runtime/kernels/x86/kernels_avx512.h"

namespace xfeat::kernels {

void f32_conv3x3s1p1__avx512f_8x32(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                                 const float* bias, float* out, float out_min, float out_max, int row_begin,
                                 int row_end) {
  avx512::conv3x3_rows<1>(in_c, h, w, in, out_c, weights, bias, out, out_min, out_max, row_begin, row_end);
}

}  // namespace xfeat::kernels
