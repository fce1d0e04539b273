// Validated, BatchNorm-folded weights: what the emitter packs. Building one checks every tensor of
// the source against the architecture, so a wrong file fails here, before anything is written.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "codegen/model/tensor_map.h"
#include "codegen/model/xfeat_architecture.h"

namespace xfeat::codegen {

struct FoldedLayer {
  LayerSpec spec;
  std::vector<float> weight;  // OIHW (convs) or [out][in] (linears), BatchNorm folded in
  std::vector<float> bias;    // [out]
};

struct FoldedModel {
  std::vector<FoldedLayer> backbone;      // backbone_layers() order
  std::vector<FoldedLayer> fine_matcher;  // empty when the source has no fine_matcher

  const FoldedLayer& backbone_layer(const std::string& name) const;
};

// Folds y = (W x + b - mean) / sqrt(var + eps) into W' = W * s, b' = (b - mean) * s,
// s = 1 / sqrt(var + eps), per output channel. `bias` may be empty (conv without bias).
void fold_batch_norm(std::vector<float>* weight, std::vector<float>* bias, int out_c,
                     const std::vector<float>& running_mean, const std::vector<float>& running_var,
                     double eps);

// Accepts, per BasicLayer, the checkpoint form (P.layer.0.weight + P.layer.1.running_mean/var
// [+ num_batches_tracked], optional P.layer.0.bias) or the folded form (P.layer.0.weight +
// P.layer.0.bias). The backbone is required; the fine_matcher is all or nothing. A missing,
// misshaped or unexpected tensor throws CodegenError naming it; `label` names the source.
FoldedModel fold_model(const TensorMap& tensors, const std::string& label);

}  // namespace xfeat::codegen
