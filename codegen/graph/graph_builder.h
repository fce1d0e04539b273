// Appends buffers and ops to a Graph, with the shapes of XFeat's layers: what the sparse and the
// dense graph builders share.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codegen/graph/graph.h"

namespace xfeat::codegen {

class GraphBuilder {
 public:
  explicit GraphBuilder(Graph* graph) : g_(*graph) {}

  int buffer(const std::string& name, int c, int h, int w);
  // A new buffer `out_name` (c x h x w) written by one op reading `inputs`; returns its id.
  int op(OpKind kind, std::vector<int> inputs, const std::string& out_name, int c, int h, int w,
         const std::string& layer = "", bool relu = false, int64_t macs = 0);
  const Buffer& at(int id) const { return g_.buffers[id]; }
  Op& last_op() { return g_.ops.back(); }

  // One weighted conv of the layer table ("block1.0") on buffer `in`; throws on a channel mismatch.
  int conv(const std::string& layer_name, int in);
  // Convs prefix.0 .. prefix.(count-1) in order.
  int block(const std::string& prefix, int count, int in);

  // XFeatNet.forward from block1 to block_fusion: `normalized` is the instance-normalised input,
  // `pooled` its 4x4 average (skip1.0). Returns feats, 64 x H/8 x W/8.
  int backbone_features(int normalized, int pooled);
  // heatmap_head and its sigmoid: the reliability map, 1 x H/8 x W/8.
  int reliability(int feats);

 private:
  Graph& g_;
};

// Sets every buffer's first and last op from the op list; `outputs` (-1 entries ignored) are
// marked graph outputs and kept alive to the end of the graph.
void compute_lifetimes(Graph* g, const std::vector<int>& outputs);

}  // namespace xfeat::codegen
