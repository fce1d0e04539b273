#include "codegen/planner/plan_graph.h"

#include <vector>

#include "codegen/codegen_error.h"
#include "codegen/planner/arena_planner.h"

namespace xfeat::codegen {

size_t plan_graph_arena(Graph* graph, size_t alignment) {
  std::vector<unsigned char> scratch(graph->buffers.size() * GreedyArenaPlanner::kPerBufferBytes);
  GreedyArenaPlanner planner(scratch.data(), scratch.size(), alignment);
  for (const Buffer& b : graph->buffers)
    if (!planner.add_buffer(b.bytes(), b.first_op, b.last_op))
      throw CodegenError("planner: cannot add buffer " + b.name);
  for (size_t i = 0; i < graph->buffers.size(); ++i) planner.offset_of(static_cast<int>(i), &graph->buffers[i].offset);
  if (planner.any_buffers_overlap()) throw CodegenError("planner: overlapping live buffers (planner bug)");
  return planner.arena_bytes();
}

}  // namespace xfeat::codegen
