// ONNX exports of XFeat into the same canonical TensorMap as read_checkpoint: backbone and heads
// (BatchNorm folded or kept) and/or the fine matcher MLP. A file holding only one of them returns
// what it has; one holding neither, or a malformed one, throws CodegenError naming the file and
// the layer at fault. Names and mapping rules: onnx_conv_layers.h, onnx_fine_matcher.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codegen/model/tensor_map.h"

namespace xfeat::codegen {

// `label` names the file in errors.
TensorMap read_onnx(const std::vector<uint8_t>& bytes, const std::string& label);
TensorMap read_onnx_file(const std::string& path);

}  // namespace xfeat::codegen
