// The XFeat network as the generator knows it: every weighted layer, its shape and how it is
// stored in the official checkpoint (see ../shared/tools/xfeat_reference.py for the forward pass).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace xfeat::codegen {

enum class LayerKind {
  kConvBnRelu,    // BasicLayer: conv (no bias) + BatchNorm(affine=False) + ReLU: P.layer.0/P.layer.1
  kConv,          // plain conv with bias: P.weight, P.bias
  kLinearBnRelu,  // fine_matcher Linear + BatchNorm1d(affine=False) + ReLU: P.weight/bias + Q.running_*
  kLinear,        // last fine_matcher Linear
};

struct LayerSpec {
  std::string name;  // module path: "block1.0", "skip1.1", "fine_matcher.0"
  LayerKind kind;
  int out_c, in_c;
  int kernel;  // 3 or 1 for convs, 0 for linears
  int stride;
  std::string bn_name;  // BatchNorm module path for the *BnRelu kinds ("fine_matcher.1")
};

constexpr double kBatchNormEps = 1e-5;

// The 27 backbone convs in forward order (also the order Conv nodes appear in ONNX exports).
const std::vector<LayerSpec>& backbone_layers();
// The 5 Linear layers of the match-refinement MLP (128-512-512-512-512-64).
const std::vector<LayerSpec>& fine_matcher_layers();

std::vector<int64_t> weight_shape(const LayerSpec& layer);  // OIHW for convs, [out,in] for linears

// True for the *BnRelu kinds: an affine-free BatchNorm (bn_name) follows the layer.
inline bool has_batchnorm(const LayerSpec& layer) {
  return layer.kind == LayerKind::kConvBnRelu || layer.kind == LayerKind::kLinearBnRelu;
}
// The checkpoint module holding the layer's weight and bias: "block1.0.layer.0" for a BasicLayer
// conv, the layer itself otherwise ("skip1.1", "fine_matcher.0").
std::string weight_module(const LayerSpec& layer);

}  // namespace xfeat::codegen
