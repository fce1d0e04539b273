#include "codegen/graph/graph_builder.h"

#include <algorithm>

#include "codegen/codegen_error.h"
#include "codegen/model/xfeat_architecture.h"

namespace xfeat::codegen {
namespace {

const LayerSpec& layer(const std::string& name) {
  for (const auto& l : backbone_layers())
    if (l.name == name) return l;
  throw CodegenError("graph: unknown layer " + name);
}

}  // namespace

int GraphBuilder::buffer(const std::string& name, int c, int h, int w) {
  Buffer b;
  b.name = name;
  b.c = c;
  b.h = h;
  b.w = w;
  g_.buffers.push_back(b);
  return static_cast<int>(g_.buffers.size()) - 1;
}

int GraphBuilder::op(OpKind kind, std::vector<int> inputs, const std::string& out_name, int c, int h, int w,
                     const std::string& layer_name, bool relu, int64_t macs) {
  const int out = buffer(out_name, c, h, w);
  Op o;
  o.kind = kind;
  o.layer = layer_name;
  o.inputs = std::move(inputs);
  o.output = out;
  o.relu = relu;
  o.macs = macs;
  g_.ops.push_back(std::move(o));
  return out;
}

int GraphBuilder::conv(const std::string& layer_name, int in) {
  const LayerSpec& spec = layer(layer_name);
  const Buffer& x = at(in);
  if (x.c != spec.in_c) throw CodegenError("graph: " + layer_name + " expects " + std::to_string(spec.in_c) + " channels");
  const int h = spec.stride == 2 ? (x.h + 1) / 2 : x.h;
  const int w = spec.stride == 2 ? (x.w + 1) / 2 : x.w;
  OpKind kind = spec.kernel == 1 ? OpKind::kConv1x1 : (spec.stride == 2 ? OpKind::kConv3x3s2 : OpKind::kConv3x3s1);
  const int64_t macs = int64_t{spec.out_c} * spec.in_c * spec.kernel * spec.kernel * h * w;
  return op(kind, {in}, layer_name, spec.out_c, h, w, layer_name, spec.kind == LayerKind::kConvBnRelu, macs);
}

int GraphBuilder::block(const std::string& prefix, int count, int in) {
  for (int i = 0; i < count; ++i) in = conv(prefix + "." + std::to_string(i), in);
  return in;
}

int GraphBuilder::backbone_features(int normalized, int pooled) {
  const int x1 = block("block1", 4, normalized);
  const int skip = conv("skip1.1", pooled);
  const Buffer s1 = at(x1);  // a copy: op() grows the buffer list
  const int x1s = op(OpKind::kAdd, {x1, skip}, "block1+skip1", s1.c, s1.h, s1.w);
  const int x2 = block("block2", 2, x1s);
  const int x3 = block("block3", 3, x2);
  const int x4 = block("block4", 3, x3);
  const int x5 = block("block5", 4, x4);
  const Buffer s3 = at(x3);
  const int x4u = op(OpKind::kResizeBilinear, {x4}, "block4_up", 64, s3.h, s3.w);
  const int x5u = op(OpKind::kResizeBilinear, {x5}, "block5_up", 64, s3.h, s3.w);
  const int sum34 = op(OpKind::kAdd, {x3, x4u}, "x3+x4", 64, s3.h, s3.w);
  const int fused_in = op(OpKind::kAdd, {sum34, x5u}, "x3+x4+x5", 64, s3.h, s3.w);
  return block("block_fusion", 3, fused_in);
}

int GraphBuilder::reliability(int feats) {
  const int heat_logit = block("heatmap_head", 3, feats);
  const Buffer f = at(feats);
  return op(OpKind::kSigmoid, {heat_logit}, "reliability", 1, f.h, f.w);
}

void compute_lifetimes(Graph* g, const std::vector<int>& outputs) {
  const int last = static_cast<int>(g->ops.size()) - 1;
  for (int i = 0; i <= last; ++i) {
    const Op& op = g->ops[i];
    g->buffers[op.output].first_op = i;
    g->buffers[op.output].last_op = std::max(g->buffers[op.output].last_op, i);
    for (int in : op.inputs)
      if (in != kFrameInput) g->buffers[in].last_op = std::max(g->buffers[in].last_op, i);
  }
  for (int id : outputs) {
    if (id < 0) continue;
    g->buffers[id].graph_output = true;
    g->buffers[id].last_op = last;
  }
}

}  // namespace xfeat::codegen
