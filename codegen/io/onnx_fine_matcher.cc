#include "codegen/io/onnx_fine_matcher.h"

#include <utility>

#include "codegen/codegen_error.h"
#include "codegen/io/layer_assignment.h"
#include "codegen/io/onnx_batchnorm.h"
#include "codegen/io/onnx_export_names.h"
#include "codegen/io/onnx_tensor.h"
#include "codegen/model/xfeat_architecture.h"

namespace xfeat::codegen {
namespace {

// One Linear as the export spells it.
struct LinearNode {
  const onnx::NodeProto* node = nullptr;
  const onnx::TensorProto* weight = nullptr;
  std::string weight_name;
  bool weight_is_out_in = false;  // Gemm transB=1 stores PyTorch's [out,in]; else [in,out]
  const onnx::TensorProto* bias = nullptr;
  std::string bias_name;
  std::string output;  // where a following BatchNormalization reads from
};

// MatMul(x, W) + Add(b): the Add consuming the MatMul output with a constant other operand.
void attach_add_bias(const OnnxGraphView& view, LinearNode& linear) {
  for (const onnx::NodeProto* add : view.first_input_consumers(linear.output)) {
    if (add->op_type() != "Add" || add->input_size() != 2 || add->output_size() < 1) continue;
    if (const onnx::TensorProto* bias = view.constant(add->input(1))) {
      linear.bias = bias;
      linear.bias_name = add->input(1);
      linear.output = add->output(0);
      return;
    }
  }
}

// Gemm computes alpha * A' * B' + beta * C; Linear is the case alpha = beta = 1, A untransposed.
void check_gemm_is_linear(const OnnxGraphView& view, const onnx::NodeProto& node) {
  if (int_attribute(node, "transA", 0) != 0 || float_attribute(node, "alpha", 1.0f) != 1.0f ||
      float_attribute(node, "beta", 1.0f) != 1.0f) {
    throw CodegenError(view.label() + ": " + view.describe(node) +
                       " is not a plain Linear (transA, alpha or beta differ from 0, 1, 1)");
  }
}

std::vector<LinearNode> find_linear_nodes(const OnnxGraphView& view) {
  std::vector<LinearNode> linears;
  for (const onnx::NodeProto& node : view.graph().node()) {
    const bool gemm = node.op_type() == "Gemm";
    if ((!gemm && node.op_type() != "MatMul") || node.input_size() < 2 || node.output_size() < 1) {
      continue;
    }
    LinearNode linear;
    linear.weight = view.constant(node.input(1));
    if (!linear.weight) continue;  // activations times activations: not a layer
    linear.node = &node;
    linear.weight_name = node.input(1);
    linear.output = node.output(0);
    if (gemm) {
      check_gemm_is_linear(view, node);
      linear.weight_is_out_in = int_attribute(node, "transB", 0) != 0;
      if (has_input(node, 2)) {
        linear.bias = view.constant(node.input(2));
        linear.bias_name = node.input(2);
        if (!linear.bias) {
          throw CodegenError(view.label() + ": " + view.describe(node) + " takes its bias '" +
                             node.input(2) + "' from the graph, not from an initializer");
        }
      }
    } else {
      attach_add_bias(view, linear);
    }
    linears.push_back(linear);
  }
  return linears;
}

std::vector<int64_t> out_in_shape(const LinearNode& linear) {
  std::vector<int64_t> dims = onnx_dims(*linear.weight);
  if (dims.size() == 2 && !linear.weight_is_out_in) std::swap(dims[0], dims[1]);
  return dims;
}

Tensor out_in_weight(const OnnxGraphView& view, const LinearNode& linear, const std::string& what) {
  Tensor stored = tensor_from_onnx(*linear.weight, what);
  if (linear.weight_is_out_in) return stored;
  const int64_t in = stored.shape[0];
  const int64_t out = stored.shape[1];
  Tensor transposed;
  transposed.shape = {out, in};
  transposed.data.resize(stored.data.size());
  for (int64_t i = 0; i < in; ++i) {
    for (int64_t o = 0; o < out; ++o) {
      transposed.data[static_cast<size_t>(o * in + i)] =
          stored.data[static_cast<size_t>(i * out + o)];
    }
  }
  return transposed;
}

void read_linear(const OnnxGraphView& view, const LinearNode& linear, const LayerSpec& spec,
                 TensorMap& out) {
  const std::string where =
      view.label() + ": " + view.describe(*linear.node) + " (" + spec.name + ")";
  if (!linear.bias) throw CodegenError(where + " has no bias; XFeat's Linear layers have one");
  Tensor bias = tensor_from_onnx(*linear.bias, where + " bias '" + linear.bias_name + "'");
  if (static_cast<int64_t>(bias.data.size()) != spec.out_c) {
    throw CodegenError(where + " bias has shape " + shape_string(bias.shape) + ", expected [" +
                       std::to_string(spec.out_c) + "]");
  }
  bias.shape = {spec.out_c};

  const onnx::NodeProto* batchnorm = batchnorm_consuming(view, linear.output);
  if (has_batchnorm(spec)) {
    if (!batchnorm) {
      throw CodegenError(where + " is not followed by BatchNormalization " + spec.bn_name +
                         " (exports with BatchNorm folded into the Linear are not supported)");
    }
    BatchNormStatistics stats =
        read_affine_free_batchnorm(view, *batchnorm, spec.bn_name, spec.out_c);
    out[spec.bn_name + ".running_mean"] = std::move(stats.running_mean);
    out[spec.bn_name + ".running_var"] = std::move(stats.running_var);
  } else if (batchnorm) {
    throw CodegenError(where + " is followed by " + view.describe(*batchnorm) + ", but XFeat's " +
                       spec.name + " has no BatchNorm after it");
  }
  out[spec.name + ".weight"] =
      out_in_weight(view, linear, where + " weight '" + linear.weight_name + "'");
  out[spec.name + ".bias"] = std::move(bias);
}

}  // namespace

void read_onnx_fine_matcher(const OnnxGraphView& view, TensorMap& out) {
  const std::vector<LinearNode> linears = find_linear_nodes(view);
  if (linears.empty()) return;  // e.g. a backbone-only export

  const std::vector<LayerSpec>& specs = fine_matcher_layers();
  std::vector<std::string> layer_names;
  std::vector<ExpectedLayer> expected;
  for (const LayerSpec& spec : specs) {
    layer_names.push_back(spec.name);
    expected.push_back({spec.name, shape_string(weight_shape(spec))});
  }
  std::vector<LayerCandidate> candidates;
  for (const LinearNode& linear : linears) {
    LayerCandidate candidate;
    candidate.description = view.describe(*linear.node);
    candidate.signature = shape_string(out_in_shape(linear));
    candidate.named_layer = layer_named_by(linear.weight_name, layer_names, {".weight"});
    candidate.named_by = linear.weight_name;
    if (candidate.named_layer.empty() && linear.bias) {
      candidate.named_layer = layer_named_by(linear.bias_name, layer_names, {".bias"});
      candidate.named_by = linear.bias_name;
    }
    candidates.push_back(candidate);
  }
  const std::vector<size_t> assignment = assign_layers(
      expected, candidates,
      {view.label(), "linear layers (Gemm, or MatMul with a constant weight)", "the fine matcher"});
  for (size_t i = 0; i < specs.size(); ++i)
    read_linear(view, linears[assignment[i]], specs[i], out);
}

}  // namespace xfeat::codegen
