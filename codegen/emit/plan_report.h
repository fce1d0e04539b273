// plan.json: the human- and machine-readable account of one planned graph (shapes, MACs, arena
// offsets, peak bytes), written next to the generated code.
#pragma once

#include <string>

#include "codegen/emit/cpp_emitter.h"

namespace xfeat::codegen {

std::string plan_report_json(const PlannedGraph& planned, size_t weight_bytes, const std::string& source);
std::string plan_summary_line(const PlannedGraph& planned, size_t weight_bytes);

}  // namespace xfeat::codegen
