// Weight layouts the convolution and linear kernels read, and the one function that produces each
// (pack_conv_weights, pack_linear_weights).
//
// The generic convolutions read the folded weights as they are (OIHW, bias [out_c]); the generic
// linear kernel reads the Linear weight [out][in] transposed, [in][out] (kTransposed), so one
// input's weights are contiguous along the outputs. The NEON register-tile kernels read them
// "output-channel blocked": output channels in blocks of `block` (the convolutions' tile height
// MR, the linear GEMM's tile width NR), and within a block the `block` weights of one (input
// channel, tap) side by side, so one vector load feeds a column (row) of the register tile:
//
//   packed[((ob * in_c + ic) * taps + t) * block + j] = oihw[((ob * block + j) * in_c + ic) * taps + t]
//   packed_bias[ob * block + j]                       = bias[ob * block + j]
//
// with taps = kernel * kernel (9 or 1, row-major ky, kx; 1 for a Linear, whose [out][in] weight
// is OIHW with one tap) and zeros for output channels past out_c, so a partial last block
// computes zeros that the kernel does not store. codegen (codegen/emit/weight_packer.cc) packs at
// build time; the kernel tests pack with the same code.
// Host and device code: no intrinsics here.
#pragma once

#include <cassert>
#include <cstddef>

#include "runtime/kernels/winograd_f4x4_3x3.h"

namespace xfeat::kernels {

enum class WeightLayout {
  kOihw,            // as folded: OIHW weights, bias [out_c]
  kOutputBlocked8,  // output channels in blocks of 8 (the 8-row / 8-column NEON tiles), zero padded
  kTransposed,      // Linear only: [in][out], the [out][in] weight transposed; bias [out]
  // 3x3 only: each kernel Winograd-transformed to 36 positions (winograd_f4x4_3x3.h), output
  // channels blocked by 8, positions outside input channels: [ob][36][in_c][8]; bias as kOutputBlocked8.
  kWinograd4x4Blocked8,
};

// Output channels per block of a layout (1 for OIHW: nothing is padded).
constexpr int weight_layout_block(WeightLayout layout) {
  return layout == WeightLayout::kOutputBlocked8 || layout == WeightLayout::kWinograd4x4Blocked8 ? 8 : 1;
}

// Packed values per (output, input channel) of a kernel with `taps` taps: 36 Winograd positions
// for a 3x3 in kWinograd4x4Blocked8, the taps otherwise.
constexpr int packed_taps(WeightLayout layout, int taps) {
  return layout == WeightLayout::kWinograd4x4Blocked8 ? winograd::kPositions : taps;
}

// out_c rounded up to the layout's block: the length of the packed bias.
constexpr size_t packed_bias_floats(WeightLayout layout, int out_c) {
  const size_t block = static_cast<size_t>(weight_layout_block(layout));
  return (static_cast<size_t>(out_c) + block - 1) / block * block;
}

constexpr size_t packed_weight_floats(WeightLayout layout, int out_c, int in_c, int taps) {
  return packed_bias_floats(layout, out_c) * static_cast<size_t>(in_c) * static_cast<size_t>(packed_taps(layout, taps));
}

// Packs OIHW `weights` ([out_c][in_c][taps]) and `bias` ([out_c]) into `packed_weights`
// (packed_weight_floats) and `packed_bias` (packed_bias_floats).
inline void pack_conv_weights(WeightLayout layout, int out_c, int in_c, int taps, const float* weights,
                              const float* bias, float* packed_weights, float* packed_bias) {
  assert(out_c > 0 && in_c > 0 && taps > 0);
  assert(layout != WeightLayout::kTransposed);  // a Linear layout: pack_linear_weights
  const int block = weight_layout_block(layout);
  const int padded_c = static_cast<int>(packed_bias_floats(layout, out_c));
  for (int oc = 0; oc < padded_c; ++oc) packed_bias[oc] = oc < out_c ? bias[oc] : 0.0f;
  if (layout == WeightLayout::kWinograd4x4Blocked8) {
    assert(taps == 9);
    constexpr int kP = winograd::kPositions;
    for (int oc = 0; oc < padded_c; ++oc) {
      for (int ic = 0; ic < in_c; ++ic) {
        float u[kP] = {};
        if (oc < out_c) winograd::transform_kernel(weights + (static_cast<size_t>(oc) * in_c + ic) * 9, u);
        for (int p = 0; p < kP; ++p)
          packed_weights[((static_cast<size_t>(oc / block) * kP + p) * in_c + ic) * block + oc % block] = u[p];
      }
    }
    return;
  }
  for (int ob = 0; ob < padded_c / block; ++ob) {
    for (int ic = 0; ic < in_c; ++ic) {
      for (int t = 0; t < taps; ++t) {
        float* dst = packed_weights + ((static_cast<size_t>(ob) * in_c + ic) * taps + t) * block;
        for (int j = 0; j < block; ++j) {
          const int oc = ob * block + j;
          dst[j] = oc < out_c ? weights[(static_cast<size_t>(oc) * in_c + ic) * taps + t] : 0.0f;
        }
      }
    }
  }
}

// Packs a Linear's `weights` ([out_dim][in_dim], as torch stores them) and `bias` ([out_dim]) into
// `packed_weights` (packed_weight_floats(layout, out_dim, in_dim, 1)) and `packed_bias`
// (packed_bias_floats).
inline void pack_linear_weights(WeightLayout layout, int out_dim, int in_dim, const float* weights, const float* bias,
                                float* packed_weights, float* packed_bias) {
  assert(out_dim > 0 && in_dim > 0);
  if (layout != WeightLayout::kTransposed) {
    pack_conv_weights(layout, out_dim, in_dim, 1, weights, bias, packed_weights, packed_bias);
    return;
  }
  for (int o = 0; o < out_dim; ++o) {
    packed_bias[o] = bias[o];
    for (int i = 0; i < in_dim; ++i)
      packed_weights[static_cast<size_t>(i) * out_dim + o] = weights[static_cast<size_t>(o) * in_dim + i];
  }
}

// The Linear weight W[o][i] read back from `packed` (pack_linear_weights' output in `layout`), for
// references and reports that must not care how a build packed it.
inline float packed_linear_weight(WeightLayout layout, int out_dim, int in_dim, const float* packed, int o, int i) {
  assert(o >= 0 && o < out_dim && i >= 0 && i < in_dim);
  if (layout == WeightLayout::kTransposed) return packed[static_cast<size_t>(i) * out_dim + o];
  const int block = weight_layout_block(layout);
  return packed[(static_cast<size_t>(o / block) * in_dim + i) * block + o % block];
}

}  // namespace xfeat::kernels
