// C++ for XFeat*'s fine_matcher MLP: its layer descriptors (weights in the one weights array) and
// the function that runs the five Linear layers through the linear kernel select_kernel picks for
// the weights' ISA (kernel_selection.h), ping-ponging between two caller-owned scratch buffers.
#pragma once

#include <string>

#include "codegen/emit/weight_packer.h"
#include "codegen/model/folded_model.h"

namespace xfeat::codegen {

// A model without fine_matcher weights gives a descriptor with available = false and no layers.
std::string emit_fine_matcher_cc(const FoldedModel& model, const PackedWeights& weights, const std::string& source);

}  // namespace xfeat::codegen
