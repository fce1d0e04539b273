// Builds XFeat's forward pass (../shared/tools/xfeat_reference.py, XFeatNet.forward) as a fixed
// op list. The order is chosen for memory: the small pooled input and the keypoint head are
// computed before block1 so that only the 1/8-resolution logits, not the full-resolution input,
// stay alive across block1's large early activations.
#include "codegen/codegen_error.h"
#include "codegen/graph/graph.h"
#include "codegen/graph/graph_builder.h"

#include <algorithm>

namespace xfeat::codegen {

Graph build_xfeat_graph(int frame_w, int frame_h) {
  Graph g;
  g.frame_w = frame_w;
  g.frame_h = frame_h;
  g.net_w = frame_w / 32 * 32;
  g.net_h = frame_h / 32 * 32;
  if (g.net_w < 32 || g.net_h < 32)
    throw CodegenError("frame size " + std::to_string(frame_w) + "x" + std::to_string(frame_h) +
                       " is too small: XFeat needs at least 32x32");
  const int H = g.net_h, W = g.net_w;
  GraphBuilder b(&g);

  int x = b.op(OpKind::kU8ToF32, {kFrameInput}, "frame_f32", 1, frame_h, frame_w);
  if (H != frame_h || W != frame_w) x = b.op(OpKind::kResizeBilinear, {x}, "input_resized", 1, H, W);
  x = b.op(OpKind::kInstanceNorm, {x}, "input_normalized", 1, H, W);

  const int pooled = b.op(OpKind::kAvgPool4, {x}, "skip1.0", 1, H / 4, W / 4);
  const int cells = b.op(OpKind::kSpaceToDepth8, {x}, "input_cells", 64, H / 8, W / 8);
  g.keypoint_logits = b.block("keypoint_head", 4, cells);

  g.feats = b.backbone_features(x, pooled);
  g.reliability = b.reliability(g.feats);
  const Buffer s3 = b.at(g.feats);
  g.heatmap = b.op(OpKind::kSoftmaxHeatmap8, {g.keypoint_logits}, "heatmap", 1, H, W);
  g.descriptor_map = b.op(OpKind::kL2NormChannels, {g.feats}, "descriptor_map", 64, s3.h, s3.w);

  compute_lifetimes(&g, {g.feats, g.keypoint_logits, g.reliability, g.heatmap, g.descriptor_map});
  return g;
}

size_t peak_live_bytes(const Graph& graph) {
  size_t peak = 0;
  for (int i = 0; i < static_cast<int>(graph.ops.size()); ++i) {
    size_t live = 0;
    for (const Buffer& b : graph.buffers)
      if (b.first_op <= i && i <= b.last_op) live += b.bytes();
    peak = std::max(peak, live);
  }
  return peak;
}

}  // namespace xfeat::codegen
