// C++ for XFeat*'s dense graphs: one file per (frame size, scale) with its kernel calls, arena
// offsets and DenseGraphDesc, and the declarations xfeat_model.h gets for them.
#pragma once

#include <string>
#include <vector>

#include "codegen/emit/cpp_emitter.h"

namespace xfeat::codegen {

std::string emit_dense_graph_cc(const PlannedGraph& planned, const PackedWeights& weights, const std::string& source);

// `dense`: per frame size, its graphs in kStarScales order. Declares each dense graph, the
// fine_matcher, star_model_WxH() per size and default_star_model() for the first size.
std::string emit_star_declarations(const std::vector<PlannedGraph>& dense);

}  // namespace xfeat::codegen
