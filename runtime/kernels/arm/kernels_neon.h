// NEON fp32 kernels for ARMv8.0-A AdvSIMD (Cortex-A53: fp32 FMA, no fp16 arithmetic, no dot
// product). Each mirrors the generic kernel of the same operation (runtime/kernels/generic/
// kernels.h, the specification) and is tested against it (tests/kernels/neon_*_test.cc).
// codegen/emit/kernel_selection.cc picks them per layer; only aarch64 builds compile them.
//
// Names: <dtype>_<op>__neon_<tile>, tile = output channels x pixels of the register tile (MRxNR)
// (the linear GEMM: batch rows x outputs) or the elements per iteration (x4). Same argument lists
// as the generic kernels; the conv and linear kernels read weights and bias packed as
// WeightLayout::kOutputBlocked8 (weight_layout.h).
//
// Tolerance against the generic kernels (both round differently from exact arithmetic: NEON
// fuses multiply-adds and sums in another order):
//   convolutions: |neon - generic| <= 4 * FLT_EPSILON * sqrt(K) * (|bias| + sum |w * x|), K the
//     reduction length (in_c * 9 or in_c) plus one for the bias; the bound each of them keeps
//     against exact arithmetic (2 * eps * sqrt(K) * magnitude, the generic test's), twice.
//   linear (f32_linear__neon_8x8): the convolution bound with K = in_dim + 1 (the inputs plus the
//     bias), per output; tests/kernels/neon_linear_test.cc checks it on random and tail shapes.
//   softmax_heatmap8: exp is a degree-5 polynomial, within 2 ulp of the exact exp on [-87.3, 0]
//     (1.97 measured; std::exp: 0.5), and 1/sum is multiplied instead of dividing, so each
//     probability is within 1e-6 relative of the generic one (tested: 1e-6 * p + FLT_MIN); logits
//     more than 87.3 below the cell's maximum give exactly 0 where the generic kernel gives a value
//     below FLT_MIN (1.2e-38).
//   resize_bilinear, resize_bilinear_scaled: none, bit-exact (0 ulp measured). The generic kernel
//     is built with GCC's default -ffp-contract=fast, which fuses the first product of each
//     two-term sum (top = fma(l0, x0, l1 * x1), out = fma(l0y, top, l1y * bottom)); the NEON
//     kernel issues exactly those vfmaq/vmulq (its file is built with -ffp-contract=off) on the
//     same taps (resize_bilinear_taps.h). Should a compiler contract the generic kernel otherwise,
//     the two would differ by up to 4 * FLT_EPSILON * sum over the 4 taps of |l_y * l_x * x|.
//   lk_template, lk_iterate (f32_lk_template__neon_x4, f32_lk_iterate__neon_x4): the bilinear
//     sampling separable (a horizontal, then a vertical blend) and the window sums in other orders
//     (lanes, strips of columns), so each sample and sum differs by rounding;
//     tests/kernels/neon_lk_test.cc runs both pairs from the same points and guesses on a smooth
//     texture: templates agree within 1e-5 relative (sums of both signs relative to the sum of
//     their terms' magnitudes), and where the generic pair converges, the NEON pair ends with the
//     same status, positions within 1e-3 level pixels and correlation within 1e-4 (a typical
//     difference is 1e-5 px: the sums' rounding moves a Gauss-Newton step far less than epsilon).
//   scharr_gradients (f32_scharr_gradients__neon_x8): none, bit-exact: the fused multiply-adds
//     GCC's -ffp-contract=fast build of the generic kernel makes (fma(3, a, 10 b), then + 3 c).
//   instance_norm (f32_instance_norm__neon_x16 and its passes): the block sums are double sums of
//     the same terms (fused x^2 in both) in another order (eight float64x2 accumulators), so each
//     partial is within kInstanceNormBlock * DBL_EPSILON (2.3e-13) times the sum of its terms'
//     magnitudes of the generic one (tested: 1e-12); the apply pass is bit-exact. An output then
//     differs from the generic one by at most 1 ulp (tested), and only where the double result
//     lies within ~1e-12 relative of a float rounding boundary (0 differences measured on random
//     planes up to the 480x352 frame's).
//   add, space_to_depth8: none, bit-exact (the same single rounding; a copy).
//   l2norm_channels: none, bit-exact: the generic kernel's sums of squares are contracted to fused
//     multiply-adds by GCC (-ffp-contract=fast), in channel order; the NEON kernel issues exactly
//     those (vfmaq_f32, std::fma in its tail), then the same square root and division.
//   The matcher's f32_similarity_tile__neon_4x16 (runtime/match/arm/): the convolution bound
//     with K = 64 and no bias.
#pragma once

#include <cstddef>

#include "runtime/kernels/lk_refine.h"

namespace xfeat::kernels {

// 3x3 convolution, zero padding 1, bias and clamp fused: 8 output channels x 12 pixels per tile.
// s1: out is out_c x h x w.  s2: out is out_c x ((h+1)/2) x ((w+1)/2). out must not overlap in.
// Output rows [row_begin, row_end) only, as the generic kernels (kernels.h).
// Stack: a 64 KiB panel (a thread running them needs that much stack).
void f32_conv3x3s1p1__neon_8x12(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                                const float* bias, float* out, float out_min, float out_max, int row_begin,
                                int row_end);
void f32_conv3x3s2p1__neon_8x12(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                                const float* bias, float* out, float out_min, float out_max, int row_begin,
                                int row_end);

// 3x3 stride-1 convolution by Winograd F(4x4, 3x3) (see f32_conv3x3s1p1_wino4x4__generic; error
// bound against the direct convolution in runtime/kernels/winograd_f4x4_3x3.h): 8 output channels
// x 12 tiles per GEMM register tile. Weights kWinograd4x4Blocked8; output tiles [tile_begin,
// tile_end) only; `scratch` of winograd::scratch_floats(in_c) floats, the caller's. Stack: 2.3 KiB
// of input panels.
void f32_conv3x3s1p1_wino4x4__neon_8x12(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                                        const float* bias, float* out, float out_min, float out_max, int tile_begin,
                                        int tile_end, float* scratch);

// 1x1 convolution (GEMM) over `pixels` positions: 8 output channels x 12 pixels per tile;
// pixels [pixel_begin, pixel_end) only, as the generic kernel.
void f32_conv1x1__neon_8x12(int in_c, int pixels, const float* in, int out_c, const float* weights,
                            const float* bias, float* out, float out_min, float out_max, int pixel_begin,
                            int pixel_end);

// Fully connected layer on a batch (see f32_linear__generic): 8 rows x 8 outputs per tile; weights
// [ceil(out_dim/8)][in_dim][8] and bias packed by pack_linear_weights(kOutputBlocked8). out must
// not overlap in.
void f32_linear__neon_8x8(int rows, int in_dim, const float* in, int out_dim, const float* weights, const float* bias,
                          float* out, float out_min, float out_max);

// Keypoint heatmap (see f32_softmax_heatmap8__generic), 4 cells per iteration, exp by a
// 2-step range reduction and a degree-5 polynomial; cell rows [row_begin, row_end).
void f32_softmax_heatmap8__neon_rr2_p5_x4(int h, int w, const float* logits, float* heat, int row_begin,
                                          int row_end);

// Bilinear resize (see f32_resize_bilinear__generic / f32_resize_bilinear_scaled__generic), 4 output
// columns per iteration: rows interpolated along x once each (the last two kept), then blended.
// Output rows [row_begin, row_end) only, as the generic kernels. Stack: under 7 KiB of tap tables
// and rows.
void f32_resize_bilinear__neon_x4(int c, int in_h, int in_w, const float* in, int out_h, int out_w, float* out,
                                  int row_begin, int row_end);
void f32_resize_bilinear_scaled__neon_x4(int c, int in_h, int in_w, const float* in, int out_h, int out_w,
                                         float ratio_y, float ratio_x, float* out, int row_begin, int row_end);

// Instance normalisation (see f32_instance_norm__generic and its passes in kernels.h), 16 pixels
// per iteration: the block sums in eight float64x2 accumulators, the normalisation in double.
// f32_instance_norm__neon_x16 runs the two passes below as the graph's split does, so both give
// the same bits at any thread count.
void f32_instance_norm__neon_x16(int c, int pixels, const float* in, float* out, float eps);
void f32_instance_norm_partials__neon_x16(int pixels, const float* in, const double* mean, int block_begin,
                                         int block_end, double* partials);
void f32_instance_norm_apply__neon_x16(const float* in, double mean, double inv_std, float* out, int pixel_begin,
                                      int pixel_end);

// out = a + b (see f32_add__generic), 16 elements per iteration; out may alias a or b.
void f32_add__neon_x16(size_t n, const float* a, const float* b, float* out);

// Space-to-depth by 8x8 cells (see f32_space_to_depth8__generic), 4 cells per iteration; cell rows
// [row_begin, row_end).
void f32_space_to_depth8__neon_x4(int h, int w, const float* in, float* out, int row_begin, int row_end);

// Per-pixel L2 normalisation across channels (see f32_l2norm_channels__generic), 16 pixels per
// iteration; pixels [pixel_begin, pixel_end). out may alias in.
void f32_l2norm_channels__neon_x16(int c, int pixels, const float* in, float* out, int pixel_begin, int pixel_end);

// Lucas–Kanade on one point and level, as f32_lk_template__generic and f32_lk_iterate__generic:
// the window four pixels at a time.
void f32_lk_template__neon_x4(const LkPlane& prev, float x, float y, int half_window, float* scratch,
                              LkTemplate* t);
void f32_lk_iterate__neon_x4(const LkPlane& cur, const LkTemplate& t, float guess_x, float guess_y,
                             const LkParams& params, LkResult* result);

// Scharr gradients of a plane (see f32_scharr_gradients__generic), 8 pixels per step.
void f32_scharr_gradients__neon_x8(int h, int w, const float* in, int stride, float* gx, float* gy);

}  // namespace xfeat::kernels
