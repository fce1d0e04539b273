// Lays the folded weights out as one constant array, in the layout each kernel reads (for the
// generic convolutions: OIHW weights, then the bias; for the NEON convolutions and linear: output
// channels blocked by 8, runtime/kernels/weight_layout.h, as codegen/emit/kernel_selection.h
// picks per layer), every tensor starting 64-byte aligned.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "codegen/emit/kernel_selection.h"
#include "codegen/model/folded_model.h"

namespace xfeat::codegen {

struct PackedWeights {
  std::vector<float> data;
  struct Slot {
    size_t weight_offset, bias_offset;  // in floats
  };
  std::map<std::string, Slot> layers;  // by layer name
  Isa isa = Isa::kGeneric;             // the kernels the layouts are for (select_kernel)
  size_t bytes() const { return data.size() * sizeof(float); }
};

PackedWeights pack_backbone(const FoldedModel& model, Isa isa = Isa::kGeneric);

// Appends the fine_matcher's Linear layers (none if the model has no fine_matcher) in the layout
// of the linear kernel select_kernel picks for packed->isa (generic: weights transposed to
// [in][out]; neon: output-blocked by 8), then the bias.
void pack_fine_matcher(const FoldedModel& model, PackedWeights* packed);

}  // namespace xfeat::codegen
