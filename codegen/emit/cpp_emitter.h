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
std::string emit_model_header(const std::vector<PlannedGraph>& graphs, const std::string& source);

}  // namespace xfeat::codegen
