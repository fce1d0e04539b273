// Builds one scale of XFeatReference.detect_and_compute_dense as a fixed op list. The frame is
// resized twice, as the reference does: first by the scale factor (F.interpolate reads the
// source at ratio 1/scale, not in/out), then to multiples of 32; the second resize is skipped
// only when it would be the identity.
#include <cmath>
#include <cstdio>

#include "codegen/codegen_error.h"
#include "codegen/graph/graph_builder.h"
#include "codegen/graph/xfeat_dense_graph.h"

namespace xfeat::codegen {

Graph build_xfeat_dense_graph(int frame_w, int frame_h, double scale) {
  if (!(scale > 0.0)) throw CodegenError("dense graph: scale must be positive");
  Graph g;
  g.frame_w = frame_w;
  g.frame_h = frame_h;
  g.input_scale = scale;
  // torch: output size = floor(double(in) * scale_factor).
  g.scaled_w = static_cast<int>(std::floor(static_cast<double>(frame_w) * scale));
  g.scaled_h = static_cast<int>(std::floor(static_cast<double>(frame_h) * scale));
  g.net_w = g.scaled_w / 32 * 32;
  g.net_h = g.scaled_h / 32 * 32;
  if (g.net_w < 32 || g.net_h < 32)
    throw CodegenError("frame size " + std::to_string(frame_w) + "x" + std::to_string(frame_h) + " at scale " +
                       std::to_string(scale) + " is " + std::to_string(g.scaled_w) + "x" +
                       std::to_string(g.scaled_h) + ": XFeat needs at least 32x32");
  const int H = g.net_h, W = g.net_w;
  GraphBuilder b(&g);

  int x = b.op(OpKind::kU8ToF32, {kFrameInput}, "frame_f32", 1, frame_h, frame_w);
  x = b.op(OpKind::kResizeBilinearScaled, {x}, "input_scaled", 1, g.scaled_h, g.scaled_w);
  b.last_op().scale_factor = scale;
  if (H != g.scaled_h || W != g.scaled_w) x = b.op(OpKind::kResizeBilinear, {x}, "input_resized", 1, H, W);
  x = b.op(OpKind::kInstanceNorm, {x}, "input_normalized", 1, H, W);
  const int pooled = b.op(OpKind::kAvgPool4, {x}, "skip1.0", 1, H / 4, W / 4);
  g.feats = b.backbone_features(x, pooled);
  g.reliability = b.reliability(g.feats);

  compute_lifetimes(&g, {g.feats, g.reliability});
  return g;
}

std::string dense_graph_symbol(const Graph& g) {
  char scale[32];
  std::snprintf(scale, sizeof scale, "%g", g.input_scale);
  std::string s = std::to_string(g.frame_w) + "x" + std::to_string(g.frame_h) + "_s";
  for (const char* c = scale; *c; ++c) s += (*c == '.' || *c == '-') ? '_' : *c;
  return s;
}

}  // namespace xfeat::codegen
