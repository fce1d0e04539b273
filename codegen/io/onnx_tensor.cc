#include "codegen/io/onnx_tensor.h"

#include <cstring>

#include "codegen/codegen_error.h"
#include "codegen/io/tensor_limits.h"

namespace xfeat::codegen {

std::vector<int64_t> onnx_dims(const onnx::TensorProto& proto) {
  return std::vector<int64_t>(proto.dims().begin(), proto.dims().end());
}

Tensor tensor_from_onnx(const onnx::TensorProto& proto, const std::string& what) {
  if (proto.data_location() == onnx::TensorProto::EXTERNAL || proto.external_data_size() > 0) {
    throw CodegenError(what +
                       " keeps its data in an external file; re-export the model with "
                       "the weights embedded");
  }
  if (proto.data_type() != onnx::TensorProto::FLOAT) {
    std::string type = onnx::TensorProto::DataType_Name(proto.data_type());
    if (type.empty()) type = std::to_string(proto.data_type());
    throw CodegenError(what + " has data type " + type + ", only FLOAT weights are supported");
  }
  if (proto.has_segment()) throw CodegenError(what + " is segmented, which is not supported");

  Tensor tensor;
  tensor.shape = onnx_dims(proto);
  int64_t count = 1;
  for (int64_t d : tensor.shape) {
    if (d < 0 || (d > 0 && count > kMaxTensorElements / d)) {
      throw CodegenError(what + " has an invalid shape " + shape_string(tensor.shape));
    }
    count *= d;
  }
  const size_t n = static_cast<size_t>(count);
  if (proto.has_raw_data()) {
    const std::string& raw = proto.raw_data();
    if (raw.size() != n * sizeof(float)) {
      throw CodegenError(what + " has " + std::to_string(raw.size()) + " bytes of raw_data, " +
                         shape_string(tensor.shape) + " needs " +
                         std::to_string(n * sizeof(float)));
    }
    tensor.data.resize(n);
    // raw_data is little-endian by the ONNX spec; assemble the bits so any host reads it right.
    const auto* p = reinterpret_cast<const uint8_t*>(raw.data());
    for (size_t i = 0; i < n; ++i, p += 4) {
      const uint32_t bits =
          uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
      std::memcpy(&tensor.data[i], &bits, sizeof bits);
    }
  } else {
    if (static_cast<size_t>(proto.float_data_size()) != n) {
      throw CodegenError(what + " has " + std::to_string(proto.float_data_size()) +
                         " float_data values, " + shape_string(tensor.shape) + " needs " +
                         std::to_string(n));
    }
    tensor.data.assign(proto.float_data().begin(), proto.float_data().end());
  }
  return tensor;
}

}  // namespace xfeat::codegen
