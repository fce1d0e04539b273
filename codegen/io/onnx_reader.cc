#include "codegen/io/onnx_reader.h"

#include <climits>

#include "codegen/codegen_error.h"
#include "codegen/io/file_bytes.h"
#include "codegen/io/onnx_conv_layers.h"
#include "codegen/io/onnx_fine_matcher.h"
#include "codegen/io/onnx_graph_view.h"

namespace xfeat::codegen {

TensorMap read_onnx(const std::vector<uint8_t>& bytes, const std::string& label) {
  if (bytes.empty()) throw CodegenError(label + " is empty (0 bytes), not an ONNX model");
  if (bytes.size() > static_cast<size_t>(INT_MAX)) {
    throw CodegenError(label + " is larger than protobuf can parse (2 GiB)");
  }
  onnx::ModelProto model;
  if (!model.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    throw CodegenError(label + " is not an ONNX model (protobuf parse failed)");
  }
  // Protobuf accepts many byte strings as some message; a model must at least have a graph.
  if (!model.has_graph() || model.graph().node_size() == 0) {
    throw CodegenError(label + " is not an ONNX model (no graph nodes)");
  }
  const OnnxGraphView view(model.graph(), label);
  TensorMap tensors;
  read_onnx_conv_layers(view, tensors);
  read_onnx_fine_matcher(view, tensors);
  if (tensors.empty()) {
    throw CodegenError(label +
                       ": ONNX graph has neither XFeat's Conv layers nor its fine "
                       "matcher (no Conv, Gemm or weighted MatMul nodes)");
  }
  return tensors;
}

TensorMap read_onnx_file(const std::string& path) { return read_onnx(read_file_bytes(path), path); }

}  // namespace xfeat::codegen
