// Generic fp32 kernels: the specification every optimised kernel is tested against.
//
// Layout: one image (batch 1), planar channels (CHW), each plane contiguous, rows of `w` floats.
// Kernels never allocate and never fail: preconditions are asserts, the generated graph
// guarantees them. Names follow <dtype>_<op><k>x<k>s<s>p<p>__<isa>; `out_min`/`out_max` clamp the
// result (ReLU is out_min = 0, no activation is -inf/+inf).
#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>

#include "runtime/kernels/lk_refine.h"

namespace xfeat::kernels {

// 3x3 convolution, zero padding 1. weights OIHW [out_c][in_c][3][3], bias [out_c]. out must not
// overlap in (convolutions accumulate in out).
// s1: out is out_c x h x w.  s2: out is out_c x ((h+1)/2) x ((w+1)/2).
// Only output rows [row_begin, row_end) of every channel are written (0, out_h: all of them): in
// and out are the whole tensors, so a row range reads its halo rows and the image border is
// padding. Every output element is computed the same way whatever the range (the graph's row
// splits, op_split.h, stay bit-identical).
void f32_conv3x3s1p1__generic(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                              const float* bias, float* out, float out_min, float out_max, int row_begin,
                              int row_end);
void f32_conv3x3s2p1__generic(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                              const float* bias, float* out, float out_min, float out_max, int row_begin,
                              int row_end);

// 3x3 stride-1 convolution by Winograd F(4x4, 3x3) (runtime/kernels/winograd_f4x4_3x3.h: the
// error bound against the direct convolution), the same contract as f32_conv3x3s1p1__generic but
// weights packed WeightLayout::kWinograd4x4Blocked8, `scratch` of winograd::scratch_floats(in_c)
// floats, owned by the caller (the arena) and not shared with a concurrent call, and a range of
// output tiles instead of rows: only the 4x4 tiles [tile_begin, tile_end) (winograd::tile_count,
// row-major) of every channel are written (0, tile_count(h, w): all).
void f32_conv3x3s1p1_wino4x4__generic(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                                      const float* bias, float* out, float out_min, float out_max, int tile_begin,
                                      int tile_end, float* scratch);

// 1x1 convolution over `pixels` = h*w positions. weights [out_c][in_c], bias [out_c]. out must not
// overlap in. Only pixels [pixel_begin, pixel_end) of every channel are written (0, pixels: all);
// channels stay `pixels` floats apart.
void f32_conv1x1__generic(int in_c, int pixels, const float* in, int out_c, const float* weights,
                          const float* bias, float* out, float out_min, float out_max, int pixel_begin,
                          int pixel_end);

// Non-overlapping 4x4 average pool (kernel 4, stride 4): out is c x h/4 x w/4.
void f32_avgpool4x4s4__generic(int c, int h, int w, const float* in, float* out);

// Bilinear resize with PyTorch's align_corners=False rule (source = (dst + 0.5) * in/out - 0.5,
// clamped at 0, computed in double as ATen does), per channel. in and out must not overlap. Only
// output rows [row_begin, row_end) of every channel are written (0, out_h: all).
void f32_resize_bilinear__generic(int c, int in_h, int in_w, const float* in, int out_h, int out_w,
                                  float* out, int row_begin, int row_end);

// The same with explicit source-per-destination ratios, as F.interpolate(scale_factor=s) runs it:
// ratio = float(1.0 / s), output size floor(in * s) (not in/out: 480 * 0.6 -> 288 reads with
// 1/0.6 rounded to float). f32_resize_bilinear is ratio = float(in) / out.
void f32_resize_bilinear_scaled__generic(int c, int in_h, int in_w, const float* in, int out_h, int out_w,
                                         float ratio_y, float ratio_x, float* out, int row_begin, int row_end);

// 8-bit grey to fp32 divided by `divisor` (255 for the network input): a true division, as the
// reference's `.float() / 255.0`; multiplying by 1/255 differs for half the byte values.
// `stride_bytes` >= w; out is h x w.
void u8_to_f32__generic(int h, int w, const uint8_t* in, int stride_bytes, float divisor, float* out);

// Per-channel normalisation to zero mean, unit (biased) variance: (x - mean) / sqrt(var + eps).
// out may alias in.
void f32_instance_norm__generic(int c, int pixels, const float* in, float* out, float eps);

// The same for one plane in passes that threads can share, as the graph splits a 1-channel
// instance norm (f32_instance_norm__generic is these passes in one call, so the bits agree):
//   1. f32_instance_norm_partials over blocks [0, B): partials[b] = sum of block b's x (a call on
//      blocks [b0, b1) writes partials[0 .. b1 - b0));
//   2. mean = instance_norm_total(B, partials) / pixels;
//   3. f32_instance_norm_partials with &mean: partials[b] = sum of block b's (x - mean)^2;
//   4. inv_std = instance_norm_inv_std(instance_norm_total(B, partials), pixels, eps);
//   5. f32_instance_norm_apply over pixel ranges covering [0, pixels).
// Blocks are kInstanceNormBlock pixels (B = instance_norm_blocks(pixels)), fixed whatever the
// split, and every sum is in double, in ascending pixel (block) order.
constexpr int kInstanceNormBlock = 1024;
inline int instance_norm_blocks(int pixels) { return (pixels + kInstanceNormBlock - 1) / kInstanceNormBlock; }
void f32_instance_norm_partials__generic(int pixels, const float* in, const double* mean, int block_begin,
                                         int block_end, double* partials);
double instance_norm_total(int blocks, const double* partials);
double instance_norm_inv_std(double squares, int pixels, float eps);
// out[p] = (in[p] - mean) * inv_std in double, rounded once, for p in [pixel_begin, pixel_end);
// out may alias in.
void f32_instance_norm_apply__generic(const float* in, double mean, double inv_std, float* out, int pixel_begin,
                                      int pixel_end);
// The blocks [block_begin, block_end) of a partials pass (step 1 or 3) with one variant's block
// sum: block_sum(first pixel, pixel count, mean) is the sum of the block's x when mean is nullptr,
// else of its (x - *mean)^2. Every f32_instance_norm_partials variant is this loop.
template <class BlockSum>
inline void instance_norm_partials_blocks(int pixels, const float* in, const double* mean, int block_begin,
                                          int block_end, double* partials, BlockSum&& block_sum) {
  assert(pixels > 0 && in != nullptr && partials != nullptr);
  assert(0 <= block_begin && block_begin <= block_end && block_end <= instance_norm_blocks(pixels));
  for (int b = block_begin; b < block_end; ++b) {
    const int begin = b * kInstanceNormBlock;
    const int count = begin + kInstanceNormBlock < pixels ? kInstanceNormBlock : pixels - begin;
    partials[b - block_begin] = block_sum(in + begin, count, mean);
  }
}
// Steps 1-5 on each of c whole planes with one variant's passes: what every f32_instance_norm
// variant's one-call kernel is, so that it agrees with the graph's split bit for bit.
using InstanceNormPartialsFn = void (*)(int pixels, const float* in, const double* mean, int block_begin,
                                        int block_end, double* partials);
using InstanceNormApplyFn = void (*)(const float* in, double mean, double inv_std, float* out, int pixel_begin,
                                     int pixel_end);
void instance_norm_planes(int c, int pixels, const float* in, float* out, float eps, InstanceNormPartialsFn partials,
                          InstanceNormApplyFn apply);

// out = a + b, n elements; out may alias a or b.
void f32_add__generic(size_t n, const float* a, const float* b, float* out);

// out = 1 / (1 + exp(-in)); out may alias in.
void f32_sigmoid__generic(size_t n, const float* in, float* out);

// Unfold 8x8 cells into channels: out[ky*8+kx][y][x] = in[y*8+ky][x*8+kx]; in is h x w (one
// channel, h and w multiples of 8), out is 64 x h/8 x w/8. Cell rows [row_begin, row_end) of out
// only (0, h/8: all), of the whole tensors.
void f32_space_to_depth8__generic(int h, int w, const float* in, float* out, int row_begin, int row_end);

// Keypoint heatmap: softmax over the 65 logit channels at each cell, dustbin (channel 64) dropped,
// each cell's 64 probabilities laid out as its 8x8 pixels. logits 65 x h x w, heat (8h) x (8w).
// Cell rows [row_begin, row_end) only (0, h: all), of the whole tensors.
void f32_softmax_heatmap8__generic(int h, int w, const float* logits, float* heat, int row_begin, int row_end);

// Divide each pixel's c-vector by max(||v||2, 1e-12) (torch.nn.functional.normalize, dim=1).
// in and out are c x pixels; out may alias in. Pixels [pixel_begin, pixel_end) only (0, pixels: all).
void f32_l2norm_channels__generic(int c, int pixels, const float* in, float* out, int pixel_begin, int pixel_end);

// Fully connected layer on a batch: out[r][o] = clamp(bias[o] + sum_i in[r][i] * W[o][i]), sums in
// ascending i. weights_t is W transposed, in_dim x out_dim (weights_t[i * out_dim + o] = W[o][i]);
// in is rows x in_dim, out rows x out_dim, row-major. out must not overlap in.
void f32_linear__generic(int rows, int in_dim, const float* in, int out_dim, const float* weights_t,
                         const float* bias, float* out, float out_min, float out_max);

// Image pyramid step: out (out_h x out_w, out_h = (in_h + 1) / 2, out_w = (in_w + 1) / 2) is `in`
// smoothed by the 5x5 binomial [1 4 6 4 1]^2 / 256 at the even pixels (out(y, x) centred on in(2y,
// 2x), as OpenCV's pyrDown). in must be readable 2 pixels beyond every edge (rows `in_stride`
// floats apart); out rows are `out_stride` floats apart, not overlapping in.
void f32_pyramid_down2__generic(int in_h, int in_w, const float* in, int in_stride, float* out, int out_stride);

// Scharr x and y gradients of the h x w plane `in` (readable one pixel beyond every edge), /32 so
// they are grey levels per pixel; gx and gy are laid out as `in` (rows `stride` floats apart).
void f32_scharr_gradients__generic(int h, int w, const float* in, int stride, float* gx, float* gy);

// Lucas–Kanade on one pyramid level (runtime/kernels/lk_refine.h), in two steps so that the
// template is made once per point and level and only the iterations have SIMD variants.
// f32_lk_template: the window of `prev` (and its gradient planes) around (x, y), in view
// (lk_in_view), prev padded by lk_required_pad(half_window); the template points into prev when
// (x, y) is a pixel, else into `scratch` (lk_template_scratch_floats(half_window) floats).
void f32_lk_template__generic(const LkPlane& prev, float x, float y, int half_window, float* scratch,
                              LkTemplate* t);
// f32_lk_iterate: from (guess_x, guess_y) in `cur` (padded alike), where the template's centre
// pixel is first guessed, each iteration samples the window there and steps by the Gauss-Newton
// solution of the gain- and bias-compensated residual (cur - mean) * gain - (template - mean).
// A degenerate template returns at once.
void f32_lk_iterate__generic(const LkPlane& cur, const LkTemplate& t, float guess_x, float guess_y,
                             const LkParams& params, LkResult* result);

}  // namespace xfeat::kernels
