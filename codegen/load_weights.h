// Reads weight files of any supported format (official checkpoint .pt, ONNX export), chosen by
// content, not by file name; several files merge into one set (e.g. backbone + fine matcher).
#pragma once

#include <string>
#include <vector>

#include "codegen/model/tensor_map.h"

namespace xfeat::codegen {

struct LoadedWeights {
  TensorMap tensors;
  std::string source;  // "xfeat.pt fnv1a64:…", recorded in every generated file
};

LoadedWeights load_weight_files(const std::vector<std::string>& paths);

}  // namespace xfeat::codegen
