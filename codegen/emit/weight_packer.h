// Lays the folded weights out as one constant array, in the layout each kernel reads (for the
// generic kernels: OIHW weights, then the bias), every tensor starting 64-byte aligned.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "codegen/model/folded_model.h"

namespace xfeat::codegen {

struct PackedWeights {
  std::vector<float> data;
  struct Slot {
    size_t weight_offset, bias_offset;  // in floats
  };
  std::map<std::string, Slot> layers;  // by layer name
  size_t bytes() const { return data.size() * sizeof(float); }
};

PackedWeights pack_backbone(const FoldedModel& model);

}  // namespace xfeat::codegen
