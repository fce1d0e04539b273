// AVX-512F fp32 kernels for x86-64 development hosts (Skylake-SP, Ice Lake, Zen 4, Zen 5 and
// later). Each mirrors the generic kernel of the same operation (runtime/kernels/generic/
// kernels.h, the specification) and is tested against it (tests/kernels/blocked_conv_test.cc,
// winograd_test.cc and avx512_*_test.cc; the tests skip on a CPU without AVX-512F).
// codegen/emit/kernel_selection.cc picks them per layer for `--isa avx512`; only x86-64 builds
// compile them (with -mavx512f), and a graph that calls them refuses to run on a CPU without
// AVX-512F (runtime/kernels/isa_support.h). The product runs NEON on Cortex-A53; these exist so the
// x86-64 machines the library is developed and tested on run it at their speed.
//
// Names: <dtype>_<op>__avx512f_<tile>, tile = output channels x pixels of the register tile
// (MRxNR), or x<elements per iteration> for the other ops. Same argument lists as the generic
// kernels; direct convolution weights and bias packed as WeightLayout::kOutputBlocked8
// (weight_layout.h), the Winograd one's as kWinograd4x4Blocked8, as for the NEON kernels.
//
// Tolerance of the direct convolutions against the generic kernels (FMA rounds once per
// multiply-add, and the sums run in another order): the NEON kernels' bound
// (runtime/kernels/arm/kernels_neon.h),
//   |avx512 - generic| <= 4 * FLT_EPSILON * sqrt(K) * (|bias| + sum |w * x|),  K = in_c * k * k + 1.
#pragma once

#include <cstddef>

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

// 3x3 convolution, stride 1, zero padding 1, bias and clamp fused, by Winograd F(4x4, 3x3)
// (winograd_f4x4_3x3.h), the arguments of f32_conv3x3s1p1_wino4x4__generic: GEMM tile 16 output
// channels x 16 tiles (one tile per lane), tiles [tile_begin, tile_end) only. Its scratch holds
// V[36][in_c][16] and M[36][16][16] (wider than winograd::scratch_floats's 12-tile blocks).
// Tolerance: within the Winograd bound of the exact convolution (winograd_f4x4_3x3.h), and within
// that same bound of the generic Winograd kernel (3.5 / 8 of it measured: the transforms amplify
// every rounding difference, FMA's single roundings in the GEMM and in the transforms GCC fuses).
constexpr int kWino4x4Avx512BlockTiles = 16;
constexpr int kWino4x4Avx512GemmChannels = 16;
constexpr size_t wino4x4_avx512_scratch_floats(int in_c) {
  return static_cast<size_t>(36) * kWino4x4Avx512BlockTiles * (static_cast<size_t>(in_c) + kWino4x4Avx512GemmChannels);
}
void f32_conv3x3s1p1_wino4x4__avx512f_16x16(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                                            const float* bias, float* out, float out_min, float out_max,
                                            int tile_begin, int tile_end, float* scratch);

// Instance normalisation (see f32_instance_norm__generic and its passes in kernels.h), 32 pixels
// per iteration: the block sums in four zmm accumulators of doubles, the normalisation in double.
// f32_instance_norm__avx512f_x32 runs the two passes below as the graph's split does, so both give
// the same bits at any thread count. Tolerance: the block sums are double sums of the same terms in
// another order (and (x - mean)^2 fused, which x86-64's generic build does not), within
// kInstanceNormBlock * DBL_EPSILON times their terms' magnitudes (tested: 1e-12); the apply pass is
// bit-exact; an output differs from the generic one by at most 1 ulp.
void f32_instance_norm__avx512f_x32(int c, int pixels, const float* in, float* out, float eps);
void f32_instance_norm_partials__avx512f_x32(int pixels, const float* in, const double* mean, int block_begin,
                                             int block_end, double* partials);
void f32_instance_norm_apply__avx512f_x32(const float* in, double mean, double inv_std, float* out, int pixel_begin,
                                          int pixel_end);

// Bilinear resize to an output size (see f32_resize_bilinear__generic), 16 output columns per
// vector: bit-exact with the generic kernel (the same taps, products and sums, none fused; the
// generic kernel's x86-64 build fuses none either). Output rows [row_begin, row_end) only.
void f32_resize_bilinear__avx512f_x16(int c, int in_h, int in_w, const float* in, int out_h, int out_w, float* out,
                                      int row_begin, int row_end);

// Space-to-depth by 8x8 cells (see f32_space_to_depth8__generic), 16 cells per iteration: a copy,
// bit-exact. Cell rows [row_begin, row_end) only.
void f32_space_to_depth8__avx512f_x16(int h, int w, const float* in, float* out, int row_begin, int row_end);

// Keypoint heatmap (see f32_softmax_heatmap8__generic), 16 cells per iteration, exp by a degree-5
// polynomial scaled by scalef (within 2 ulp of the exact exp, std::exp 0.5), each probability a
// division as in the generic kernel. Tolerance: 1e-6 relative, plus FLT_MIN where results are
// subnormal. Cell rows [row_begin, row_end) only.
void f32_softmax_heatmap8__avx512f_rr2_p5_scalef_x16(int h, int w, const float* logits, float* heat, int row_begin,
                                                     int row_end);

}  // namespace xfeat::kernels
