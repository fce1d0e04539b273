// BatchNormalization nodes left unfolded in an export. XFeat's BatchNorm has no affine part, so
// the node's scale must be all 1 and its B all 0, with epsilon 1e-5; only the running statistics
// carry information, and they map onto the checkpoint's running_mean / running_var.
#pragma once

#include <cstdint>
#include <string>

#include "codegen/io/onnx_graph_view.h"
#include "codegen/model/tensor_map.h"

namespace xfeat::codegen {

struct BatchNormStatistics {
  Tensor running_mean;  // [channels]
  Tensor running_var;   // [channels]
};

// The BatchNormalization node reading `value` as its data input, or nullptr.
const onnx::NodeProto* batchnorm_consuming(const OnnxGraphView& view, const std::string& value);

// Validates `node` as XFeat's affine-free BatchNorm of `layer` (e.g. "block1.0.layer.1") over
// `channels`; throws CodegenError naming the node otherwise.
BatchNormStatistics read_affine_free_batchnorm(const OnnxGraphView& view,
                                               const onnx::NodeProto& node,
                                               const std::string& layer, int64_t channels);

}  // namespace xfeat::codegen
