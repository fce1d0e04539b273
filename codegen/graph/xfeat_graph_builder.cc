// Builds XFeat's forward pass (../shared/tools/xfeat_reference.py, XFeatNet.forward) as a fixed
// op list. The order is chosen for memory: the small pooled input and the keypoint head are
// computed before block1 so that only the 1/8-resolution logits, not the full-resolution input,
// stay alive across block1's large early activations.
#include "codegen/codegen_error.h"
#include "codegen/graph/graph.h"
#include "codegen/model/xfeat_architecture.h"

#include <algorithm>

namespace xfeat::codegen {
namespace {

class GraphBuilder {
 public:
  explicit GraphBuilder(Graph* graph) : g_(*graph) {}

  int buffer(const std::string& name, int c, int h, int w) {
    Buffer b;
    b.name = name;
    b.c = c;
    b.h = h;
    b.w = w;
    g_.buffers.push_back(b);
    return static_cast<int>(g_.buffers.size()) - 1;
  }

  int op(OpKind kind, std::vector<int> inputs, const std::string& out_name, int c, int h, int w,
         const std::string& layer = "", bool relu = false, int64_t macs = 0) {
    const int out = buffer(out_name, c, h, w);
    g_.ops.push_back(Op{kind, layer, std::move(inputs), out, relu, macs});
    return out;
  }

  const Buffer& at(int id) const { return g_.buffers[id]; }

  int conv(const std::string& layer_name, int in) {
    const LayerSpec& spec = layer(layer_name);
    const Buffer& x = at(in);
    if (x.c != spec.in_c) throw CodegenError("graph: " + layer_name + " expects " + std::to_string(spec.in_c) + " channels");
    const int h = spec.stride == 2 ? (x.h + 1) / 2 : x.h;
    const int w = spec.stride == 2 ? (x.w + 1) / 2 : x.w;
    OpKind kind = spec.kernel == 1 ? OpKind::kConv1x1 : (spec.stride == 2 ? OpKind::kConv3x3s2 : OpKind::kConv3x3s1);
    const int64_t macs = int64_t{spec.out_c} * spec.in_c * spec.kernel * spec.kernel * h * w;
    return op(kind, {in}, layer_name, spec.out_c, h, w, layer_name, spec.kind == LayerKind::kConvBnRelu, macs);
  }

  int block(const std::string& prefix, int count, int in) {
    for (int i = 0; i < count; ++i) in = conv(prefix + "." + std::to_string(i), in);
    return in;
  }

 private:
  static const LayerSpec& layer(const std::string& name) {
    for (const auto& l : backbone_layers())
      if (l.name == name) return l;
    throw CodegenError("graph: unknown layer " + name);
  }

  Graph& g_;
};

void compute_lifetimes(Graph* g) {
  const int last = static_cast<int>(g->ops.size()) - 1;
  for (int i = 0; i <= last; ++i) {
    const Op& op = g->ops[i];
    g->buffers[op.output].first_op = i;
    g->buffers[op.output].last_op = std::max(g->buffers[op.output].last_op, i);
    for (int in : op.inputs)
      if (in != kFrameInput) g->buffers[in].last_op = std::max(g->buffers[in].last_op, i);
  }
  for (int id : {g->feats, g->keypoint_logits, g->reliability, g->heatmap, g->descriptor_map}) {
    g->buffers[id].graph_output = true;
    g->buffers[id].last_op = last;
  }
}

}  // namespace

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

  const int x1 = b.block("block1", 4, x);
  const int skip = b.conv("skip1.1", pooled);
  const int x1s = b.op(OpKind::kAdd, {x1, skip}, "block1+skip1", 24, H / 4, W / 4);
  const int x2 = b.block("block2", 2, x1s);
  const int x3 = b.block("block3", 3, x2);
  const int x4 = b.block("block4", 3, x3);
  const int x5 = b.block("block5", 4, x4);
  const Buffer& s3 = b.at(x3);
  const int x4u = b.op(OpKind::kResizeBilinear, {x4}, "block4_up", 64, s3.h, s3.w);
  const int x5u = b.op(OpKind::kResizeBilinear, {x5}, "block5_up", 64, s3.h, s3.w);
  const int sum34 = b.op(OpKind::kAdd, {x3, x4u}, "x3+x4", 64, s3.h, s3.w);
  const int fused_in = b.op(OpKind::kAdd, {sum34, x5u}, "x3+x4+x5", 64, s3.h, s3.w);
  g.feats = b.block("block_fusion", 3, fused_in);
  const int heat_logit = b.block("heatmap_head", 3, g.feats);
  g.reliability = b.op(OpKind::kSigmoid, {heat_logit}, "reliability", 1, s3.h, s3.w);
  g.heatmap = b.op(OpKind::kSoftmaxHeatmap8, {g.keypoint_logits}, "heatmap", 1, H, W);
  g.descriptor_map = b.op(OpKind::kL2NormChannels, {g.feats}, "descriptor_map", 64, s3.h, s3.w);

  compute_lifetimes(&g);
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

const char* op_name(OpKind kind) {
  switch (kind) {
    case OpKind::kU8ToF32: return "u8_to_f32";
    case OpKind::kResizeBilinear: return "resize_bilinear";
    case OpKind::kInstanceNorm: return "instance_norm";
    case OpKind::kConv3x3s1: return "conv3x3s1p1";
    case OpKind::kConv3x3s2: return "conv3x3s2p1";
    case OpKind::kConv1x1: return "conv1x1";
    case OpKind::kAvgPool4: return "avgpool4x4s4";
    case OpKind::kAdd: return "add";
    case OpKind::kSigmoid: return "sigmoid";
    case OpKind::kSpaceToDepth8: return "space_to_depth8";
    case OpKind::kSoftmaxHeatmap8: return "softmax_heatmap8";
    case OpKind::kL2NormChannels: return "l2norm_channels";
  }
  return "?";
}

}  // namespace xfeat::codegen
