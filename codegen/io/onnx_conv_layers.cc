#include "codegen/io/onnx_conv_layers.h"

#include "codegen/codegen_error.h"
#include "codegen/io/layer_assignment.h"
#include "codegen/io/onnx_batchnorm.h"
#include "codegen/io/onnx_export_names.h"
#include "codegen/io/onnx_tensor.h"
#include "codegen/model/xfeat_architecture.h"

namespace xfeat::codegen {
namespace {

// ONNX inputs of Conv: X, W, optional B.
constexpr int kWeightInput = 1;
constexpr int kBiasInput = 2;

// "2" for equal values, "1x2" otherwise: how a node's strides or dilations print.
std::string per_axis(const std::vector<int64_t>& values) {
  if (values.empty()) return "1";
  bool uniform = true;
  for (int64_t v : values) uniform = uniform && v == values[0];
  if (uniform) return std::to_string(values[0]);
  std::string s;
  for (int64_t v : values) s += (s.empty() ? "" : "x") + std::to_string(v);
  return s;
}

std::string expected_signature(const LayerSpec& spec) {
  return shape_string(weight_shape(spec)) + " s" + std::to_string(spec.stride);
}

std::vector<std::string> conv_layer_names() {
  std::vector<std::string> names;
  for (const LayerSpec& spec : backbone_layers()) names.push_back(spec.name);
  return names;
}

const onnx::TensorProto& constant_input(const OnnxGraphView& view, const onnx::NodeProto& node,
                                        int input, const char* role) {
  const onnx::TensorProto* proto = view.constant(node.input(input));
  if (!proto) {
    throw CodegenError(view.label() + ": " + view.describe(node) + " takes its " + role + " '" +
                       node.input(input) + "' from the graph, not from an initializer");
  }
  return *proto;
}

LayerCandidate describe_conv(const OnnxGraphView& view, const onnx::NodeProto& node,
                             const std::vector<std::string>& layer_names) {
  if (!has_input(node, kWeightInput)) {
    throw CodegenError(view.label() + ": " + view.describe(node) + " has no weight input");
  }
  LayerCandidate candidate;
  candidate.description = view.describe(node);
  const onnx::TensorProto& weight = constant_input(view, node, kWeightInput, "weight");
  candidate.signature =
      shape_string(onnx_dims(weight)) + " s" + per_axis(ints_attribute(node, "strides"));
  const std::string dilation = per_axis(ints_attribute(node, "dilations"));
  if (dilation != "1") candidate.signature += " dilation " + dilation;
  const int64_t group = int_attribute(node, "group", 1);
  if (group != 1) candidate.signature += " group " + std::to_string(group);

  const std::string& weight_name = node.input(kWeightInput);
  const std::string by_weight =
      layer_named_by(weight_name, layer_names, {".weight", ".layer.0.weight"});
  std::string by_bias;
  if (has_input(node, kBiasInput)) {
    by_bias = layer_named_by(node.input(kBiasInput), layer_names, {".bias", ".layer.0.bias"});
  }
  if (!by_weight.empty() && !by_bias.empty() && by_weight != by_bias) {
    throw CodegenError(view.label() + ": " + candidate.description + " has weight '" + weight_name +
                       "' of " + by_weight + " but bias '" + node.input(kBiasInput) + "' of " +
                       by_bias);
  }
  candidate.named_layer = by_weight.empty() ? by_bias : by_weight;
  candidate.named_by =
      by_weight.empty() ? (by_bias.empty() ? "" : node.input(kBiasInput)) : weight_name;
  return candidate;
}

Tensor read_channel_vector(const OnnxGraphView& view, const onnx::NodeProto& node, int input,
                           const LayerSpec& spec, const char* role) {
  const std::string what = view.label() + ": " + role + " '" + node.input(input) + "' of " +
                           view.describe(node) + " (" + spec.name + ")";
  Tensor tensor = tensor_from_onnx(constant_input(view, node, input, role), what);
  if (tensor.shape != std::vector<int64_t>{spec.out_c}) {
    throw CodegenError(what + " has shape " + shape_string(tensor.shape) + ", expected [" +
                       std::to_string(spec.out_c) + "]");
  }
  return tensor;
}

void read_conv(const OnnxGraphView& view, const onnx::NodeProto& node, const LayerSpec& spec,
               TensorMap& out) {
  const std::string& layer = spec.name;
  Tensor weight = tensor_from_onnx(constant_input(view, node, kWeightInput, "weight"),
                                   view.label() + ": weight '" + node.input(kWeightInput) +
                                       "' of " + view.describe(node) + " (" + layer + ")");
  const bool has_bias = has_input(node, kBiasInput);
  const onnx::NodeProto* batchnorm =
      node.output_size() > 0 ? batchnorm_consuming(view, node.output(0)) : nullptr;

  if (!has_batchnorm(spec)) {
    if (batchnorm) {
      throw CodegenError(view.label() + ": " + view.describe(node) + " (" + layer +
                         ") is followed by " + view.describe(*batchnorm) + ", but XFeat's " +
                         layer + " is a plain Conv without BatchNorm");
    }
    if (!has_bias) {
      throw CodegenError(view.label() + ": " + view.describe(node) + " (" + layer +
                         ") has no bias; XFeat's " + layer + " has one");
    }
    out[layer + ".bias"] = read_channel_vector(view, node, kBiasInput, spec, "bias");
    out[layer + ".weight"] = std::move(weight);
    return;
  }
  if (batchnorm) {
    BatchNormStatistics stats =
        read_affine_free_batchnorm(view, *batchnorm, spec.bn_name, spec.out_c);
    out[spec.bn_name + ".running_mean"] = std::move(stats.running_mean);
    out[spec.bn_name + ".running_var"] = std::move(stats.running_var);
  } else if (!has_bias) {
    throw CodegenError(view.label() + ": " + view.describe(node) + " (" + layer +
                       ") has neither a bias (BatchNorm folded) nor a BatchNormalization after "
                       "it (BatchNorm kept)");
  }
  const std::string module = weight_module(spec);
  if (has_bias) out[module + ".bias"] = read_channel_vector(view, node, kBiasInput, spec, "bias");
  out[module + ".weight"] = std::move(weight);
}

}  // namespace

void read_onnx_conv_layers(const OnnxGraphView& view, TensorMap& out) {
  std::vector<const onnx::NodeProto*> convs;
  for (const onnx::NodeProto& node : view.graph().node()) {
    if (node.op_type() == "Conv") convs.push_back(&node);
  }
  if (convs.empty()) return;  // e.g. a fine-matcher-only export

  const std::vector<LayerSpec>& specs = backbone_layers();
  const std::vector<std::string> layer_names = conv_layer_names();
  std::vector<ExpectedLayer> expected;
  for (const LayerSpec& spec : specs) expected.push_back({spec.name, expected_signature(spec)});
  std::vector<LayerCandidate> candidates;
  for (const onnx::NodeProto* node : convs) {
    candidates.push_back(describe_conv(view, *node, layer_names));
  }
  const std::vector<size_t> assignment =
      assign_layers(expected, candidates, {view.label(), "Conv nodes", "XFeat"});
  for (size_t i = 0; i < specs.size(); ++i) read_conv(view, *convs[assignment[i]], specs[i], out);
}

}  // namespace xfeat::codegen
