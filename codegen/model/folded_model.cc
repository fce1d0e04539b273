#include "codegen/model/folded_model.h"

#include <cmath>
#include <set>

#include "codegen/codegen_error.h"

namespace xfeat::codegen {
namespace {

// Hands out the tensors of a source one by one and remembers which were used, so that whatever
// is left at the end is reported as unexpected.
class TensorTaker {
 public:
  TensorTaker(const TensorMap& tensors, const std::string& label) : tensors_(tensors), label_(label) {}

  bool has(const std::string& name) const { return tensors_.count(name) != 0; }

  const std::vector<float>& take(const std::string& name, const std::vector<int64_t>& shape) {
    auto it = tensors_.find(name);
    if (it == tensors_.end())
      throw CodegenError(label_ + ": missing tensor " + name + " (expected shape " +
                         shape_string(shape) + ")");
    if (it->second.shape != shape)
      throw CodegenError(label_ + ": tensor " + name + " has shape " + shape_string(it->second.shape) +
                         ", expected " + shape_string(shape));
    if (!it->second.is_float)
      throw CodegenError(label_ + ": tensor " + name + " is stored as integers, expected floats");
    used_.insert(name);
    return it->second.data;
  }

  // BatchNorm's step counter: accepted if present (any integer scalar), never used.
  void skip_counter(const std::string& name) {
    auto it = tensors_.find(name);
    if (it == tensors_.end()) return;
    if (element_count(it->second.shape) != 1)
      throw CodegenError(label_ + ": tensor " + name + " has shape " + shape_string(it->second.shape) +
                         ", expected a scalar");
    used_.insert(name);
  }

  void reject_leftovers() const {
    for (const auto& [name, tensor] : tensors_)
      if (!used_.count(name))
        throw CodegenError(label_ + ": unexpected tensor " + name + " " + shape_string(tensor.shape) +
                           " (not part of the XFeat architecture)");
  }

 private:
  const TensorMap& tensors_;
  const std::string& label_;
  std::set<std::string> used_;
};

FoldedLayer take_layer(TensorTaker& taker, const LayerSpec& spec) {
  FoldedLayer layer{spec, {}, {}};
  const std::vector<int64_t> out_shape = {spec.out_c};
  switch (spec.kind) {
    case LayerKind::kConv:
    case LayerKind::kLinear:
      layer.weight = taker.take(spec.name + ".weight", weight_shape(spec));
      layer.bias = taker.take(spec.name + ".bias", out_shape);
      break;
    case LayerKind::kConvBnRelu:
    case LayerKind::kLinearBnRelu: {
      // Checkpoints name the conv "P.layer.0" and the BN "P.layer.1"; linears are "P" and "Q".
      const std::string w = weight_module(spec);
      layer.weight = taker.take(w + ".weight", weight_shape(spec));
      if (taker.has(w + ".bias")) layer.bias = taker.take(w + ".bias", out_shape);
      const bool has_bn = taker.has(spec.bn_name + ".running_mean") || taker.has(spec.bn_name + ".running_var");
      if (has_bn) {
        const auto& mean = taker.take(spec.bn_name + ".running_mean", out_shape);
        const auto& var = taker.take(spec.bn_name + ".running_var", out_shape);
        taker.skip_counter(spec.bn_name + ".num_batches_tracked");
        fold_batch_norm(&layer.weight, &layer.bias, spec.out_c, mean, var, kBatchNormEps);
      } else if (layer.bias.empty()) {
        // Neither BatchNorm statistics nor a folded bias: report what the checkpoint form needs.
        taker.take(spec.bn_name + ".running_mean", out_shape);
      }
      break;
    }
  }
  return layer;
}

bool has_any_fine_matcher(const TensorMap& tensors) {
  for (const auto& entry : tensors)
    if (entry.first.rfind("fine_matcher.", 0) == 0) return true;
  return false;
}

}  // namespace

const FoldedLayer& FoldedModel::backbone_layer(const std::string& name) const {
  for (const auto& layer : backbone)
    if (layer.spec.name == name) return layer;
  throw CodegenError("no backbone layer " + name);
}

void fold_batch_norm(std::vector<float>* weight, std::vector<float>* bias, int out_c,
                     const std::vector<float>& running_mean, const std::vector<float>& running_var,
                     double eps) {
  if (bias->empty()) bias->assign(out_c, 0.0f);
  const size_t per_channel = weight->size() / out_c;
  for (int o = 0; o < out_c; ++o) {
    if (!(running_var[o] >= 0.0f))
      throw CodegenError("BatchNorm running_var[" + std::to_string(o) + "] is negative or NaN");
    const double scale = 1.0 / std::sqrt(static_cast<double>(running_var[o]) + eps);
    float* w = weight->data() + o * per_channel;
    for (size_t i = 0; i < per_channel; ++i) w[i] = static_cast<float>(w[i] * scale);
    (*bias)[o] = static_cast<float>((static_cast<double>((*bias)[o]) - running_mean[o]) * scale);
  }
}

FoldedModel fold_model(const TensorMap& tensors, const std::string& label) {
  TensorTaker taker(tensors, label);
  FoldedModel model;
  for (const auto& spec : backbone_layers()) model.backbone.push_back(take_layer(taker, spec));
  if (has_any_fine_matcher(tensors))
    for (const auto& spec : fine_matcher_layers()) model.fine_matcher.push_back(take_layer(taker, spec));
  taker.reject_leftovers();
  for (const auto* group : {&model.backbone, &model.fine_matcher})
    for (const FoldedLayer& layer : *group)
      for (const auto* values : {&layer.weight, &layer.bias})
        for (float v : *values)
          if (!std::isfinite(v))
            throw CodegenError(label + ": layer " + layer.spec.name + " has a NaN or infinite weight");
  return model;
}

}  // namespace xfeat::codegen
