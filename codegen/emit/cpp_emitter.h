// Turns planned graphs and packed weights into C++: one weights file for the whole binary and
// one file per graph with its kernel calls, constant arena offsets and GraphDesc.
#pragma once

#include <string>
#include <vector>

#include "codegen/emit/weight_packer.h"
#include "codegen/graph/graph.h"

namespace xfeat::codegen {

struct PlannedGraph {
  Graph graph;
  size_t arena_bytes = 0;
};

constexpr size_t kArenaAlignment = 64;

std::string graph_symbol(const Graph& g);  // "480x360"

std::string emit_weights_cc(const PackedWeights& weights, const std::string& source);
std::string emit_graph_cc(const PlannedGraph& planned, const PackedWeights& weights, const std::string& source);
// `extra_declarations` (C++ inside namespace xfeat::model) go after the graphs' declarations.
std::string emit_model_header(const std::vector<PlannedGraph>& graphs, const std::string& source,
                              const std::string& extra_declarations = "");

// One op's kernel call (a C++ statement), as emit_graph_cc writes it; for other graph emitters.
std::string emit_kernel_call(const Graph& g, const Op& op, const PackedWeights& weights);
// The same op split over the generated function's `ThreadPool& pool` (codegen/emit/op_split.h):
// `pool.parallel_for(n, grain, [&](int b, int e) { call on [b, e) });`, or the plain call.
std::string emit_parallel_kernel_call(const Graph& g, const Op& op, const PackedWeights& weights);
// Hexadecimal float literal ("0x1.8p+0f"): exact, so emitted constants are bit-identical.
std::string exact_float_literal(float v);

}  // namespace xfeat::codegen
