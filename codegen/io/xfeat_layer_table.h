// XFeat's parameterised layers as the published model defines them (verlab/accelerated_features
// modules/model.py), in forward order. The ONNX reader maps exported graphs onto these names so
// every weight file yields the same canonical TensorMap as xfeat.pt.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace xfeat::codegen {

// BatchNorm2d/1d(affine=False) everywhere in XFeat: y = (x - mean) / sqrt(var + eps).
inline constexpr float kXFeatBatchNormEpsilon = 1e-5f;

struct ConvLayerSpec {
  std::string name;  // "block1.0"
  int64_t out_channels;
  int64_t in_channels;
  int64_t kernel;  // square; padding is kernel / 2
  int64_t stride;
  // BasicLayer = Conv(bias=False) + BatchNorm(affine=False) + ReLU, with checkpoint tensors
  // P.layer.0.weight and P.layer.1.{running_mean,running_var,num_batches_tracked}. Otherwise a
  // plain Conv with P.weight and P.bias.
  bool basic_layer;

  std::vector<int64_t> weight_shape() const { return {out_channels, in_channels, kernel, kernel}; }
};

// The 27 convolutions: block1-5, skip1, block_fusion, heatmap_head, keypoint_head.
const std::vector<ConvLayerSpec>& xfeat_conv_layers();

struct LinearLayerSpec {
  std::string name;  // "fine_matcher.0"
  int64_t out_features;
  int64_t in_features;
  std::string batchnorm;  // the BatchNorm1d after it ("fine_matcher.1"), empty for the last
};

// The fine matcher MLP 128-512-512-512-512-64 (Linear, BN, ReLU repeated; last Linear bare).
const std::vector<LinearLayerSpec>& xfeat_fine_matcher_layers();

}  // namespace xfeat::codegen
