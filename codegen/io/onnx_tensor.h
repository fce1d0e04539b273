// One ONNX TensorProto into a Tensor. Weights must be FLOAT and embedded (raw_data or
// float_data): other types, external data and segments are refused with a message naming the
// tensor, so an unusual export fails loudly instead of producing wrong weights.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codegen/model/tensor_map.h"
#include "onnx/onnx_pb.h"

namespace xfeat::codegen {

// `what` names the tensor in errors, e.g. "initializer '1268' of xfeat.onnx".
Tensor tensor_from_onnx(const onnx::TensorProto& proto, const std::string& what);

// Dims as recorded, without decoding data (cheap, for matching shapes before reading).
std::vector<int64_t> onnx_dims(const onnx::TensorProto& proto);

}  // namespace xfeat::codegen
