// AVX-512F fp32 kernels for x86-64 development hosts (Skylake-SP, Ice Lake, Zen 4, Zen 5 and
// later). Each mirrors the generic kernel of the same operation (runtime/kernels/generic/
// kernels.h, the specification) and is tested against it (tests/kernels/blocked_conv_test.cc).
// codegen/emit/kernel_selection.cc picks them per layer for `--isa avx512`; only x86-64 builds
// compile them (with -mavx512f), and a graph that calls them refuses to run on a CPU without
// AVX-512F (runtime/kernels/isa_support.h). The product runs NEON on Cortex-A53; these exist so the
// x86-64 machines the library is developed and tested on run it at their speed.
//
// Names: <dtype>_<op>__avx512f_<tile>, tile = output channels x pixels of the register tile
// (MRxNR). Same argument lists as the generic kernels; weights and bias packed as
// WeightLayout::kOutputBlocked8 (weight_layout.h), as for the NEON kernels.
//
// Tolerance against the generic kernels (FMA rounds once per multiply-add, and the sums run in
// another order): the NEON kernels' bound (runtime/kernels/arm/kernels_neon.h),
//   |avx512 - generic| <= 4 * FLT_EPSILON * sqrt(K) * (|bias| + sum |w * x|),  K = in_c * k * k + 1.
#pragma once

namespace xfeat::kernels {

// 3x3 convolution, zero padding 1, bias and clamp fused: 8 output channels x 32 pixels per tile.
// s1: out is out_c x h x w.  s2: out is out_c x ((h+1)/2) x ((w+1)/2). out must not overlap in.
// Output rows [row_begin, row_end) only, as the generic kernels (kernels.h).
// Stack: a 64 KiB panel (a thread running them needs that much stack).
void f32_conv3x3s1p1__avx512f_8x32(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                                   const float* bias, float* out, float out_min, float out_max, int row_begin,
                                   int row_end);
void f32_conv3x3s2p1__avx512f_8x32(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                                   const float* bias, float* out, float out_min, float out_max, int row_begin,
                                   int row_end);

// 1x1 convolution (GEMM) over `pixels` positions: 8 output channels x 32 pixels per tile;
// pixels [pixel_begin, pixel_end) only, as the generic kernel.
void f32_conv1x1__avx512f_8x32(int in_c, int pixels, const float* in, int out_c, const float* weights,
                               const float* bias, float* out, float out_min, float out_max, int pixel_begin,
                               int pixel_end);

}  // namespace xfeat::kernels
