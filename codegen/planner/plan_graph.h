// Places every buffer of a graph in one arena with the greedy planner; returns the arena size.
#pragma once

#include <cstddef>

#include "codegen/graph/graph.h"

namespace xfeat::codegen {

size_t plan_graph_arena(Graph* graph, size_t alignment);

}  // namespace xfeat::codegen
