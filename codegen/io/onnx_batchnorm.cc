#include "codegen/io/onnx_batchnorm.h"

#include <cmath>

#include "codegen/codegen_error.h"
#include "codegen/io/onnx_tensor.h"
#include "codegen/model/xfeat_architecture.h"

namespace xfeat::codegen {
namespace {

// ONNX inputs of BatchNormalization: X, scale, B, input_mean, input_var.
constexpr int kScaleInput = 1;
constexpr int kBiasInput = 2;
constexpr int kMeanInput = 3;
constexpr int kVarInput = 4;
constexpr float kOnnxDefaultEpsilon = 1e-5f;
constexpr float kXFeatEpsilon = static_cast<float>(kBatchNormEps);

}  // namespace

const onnx::NodeProto* batchnorm_consuming(const OnnxGraphView& view, const std::string& value) {
  for (const onnx::NodeProto* node : view.first_input_consumers(value)) {
    if (node->op_type() == "BatchNormalization") return node;
  }
  return nullptr;
}

BatchNormStatistics read_affine_free_batchnorm(const OnnxGraphView& view,
                                               const onnx::NodeProto& node,
                                               const std::string& layer, int64_t channels) {
  const std::string where = view.label() + ": " + view.describe(node) + " (" + layer + ")";
  if (node.input_size() != 5) {
    throw CodegenError(where + " has " + std::to_string(node.input_size()) +
                       " inputs, expected X, scale, B, mean, var");
  }
  if (int_attribute(node, "training_mode", 0) != 0) {
    throw CodegenError(where + " is in training mode; export the model in eval mode");
  }
  const float epsilon = float_attribute(node, "epsilon", kOnnxDefaultEpsilon);
  if (std::fabs(epsilon - kXFeatEpsilon) > kXFeatEpsilon * 1e-3f) {
    throw CodegenError(where + " has epsilon " + std::to_string(epsilon) +
                       ", XFeat's BatchNorm uses 1e-5");
  }

  auto read = [&](int input, const char* role) {
    const onnx::TensorProto* proto = view.constant(node.input(input));
    if (!proto) {
      throw CodegenError(where + ": its " + role + " '" + node.input(input) +
                         "' is not a constant");
    }
    Tensor tensor = tensor_from_onnx(*proto, where + " " + role + " '" + node.input(input) + "'");
    if (static_cast<int64_t>(tensor.data.size()) != channels) {
      throw CodegenError(where + ": its " + role + " has shape " + shape_string(tensor.shape) +
                         ", expected [" + std::to_string(channels) + "]");
    }
    tensor.shape = {channels};
    return tensor;
  };
  auto require_all = [&](const Tensor& tensor, float value, const char* role) {
    for (float v : tensor.data) {
      if (v != value) {
        throw CodegenError(where + ": its " + role + " holds " + std::to_string(v) +
                           ", but XFeat's BatchNorm has no affine part (" + role + " must be " +
                           std::to_string(value) + ")");
      }
    }
  };
  require_all(read(kScaleInput, "scale"), 1.0f, "scale");
  require_all(read(kBiasInput, "B"), 0.0f, "B");
  return {read(kMeanInput, "mean"), read(kVarInput, "var")};
}

}  // namespace xfeat::codegen
