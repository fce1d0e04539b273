#include "codegen/emit/op_split.h"

#include "runtime/kernels/weight_layout.h"

namespace xfeat::codegen {

static_assert(kConvChannelGrain % 4 == 0, "generic conv kernels block 4 output channels");
static_assert(kConvChannelGrain % kernels::weight_layout_block(kernels::WeightLayout::kOutputBlocked8) == 0,
              "NEON conv kernels read output-channel blocks of 8");

OpSplit choose_split(const Graph& g, const Op& op) {
  const Buffer& out = g.buffers[op.output];
  const Buffer* in = op.inputs[0] == kFrameInput ? nullptr : &g.buffers[op.inputs[0]];
  switch (op.kind) {
    case OpKind::kConv3x3s1:
    case OpKind::kConv3x3s2:
    case OpKind::kConv1x1:
      return {SplitDim::kOutChannels, out.c, kConvChannelGrain};
    case OpKind::kU8ToF32:
      return {SplitDim::kRows, out.h, 1};
    case OpKind::kAdd:
    case OpKind::kSigmoid:
      return {SplitDim::kElements, out.c * out.h * out.w, kElementGrain};
    case OpKind::kAvgPool4:
      // One plane (the frame's skip branch): by output rows, each reading its own 4 input rows.
      if (in->c == 1) return {SplitDim::kRows, out.h, 1};
      return {SplitDim::kChannels, out.c, 1};
    case OpKind::kResizeBilinear:
    case OpKind::kInstanceNorm:
      if (in->c > 1) return {SplitDim::kChannels, in->c, 1};
      return {};
    // Kernels whose signature fixes plane strides from the full shape (space_to_depth8,
    // softmax_heatmap8, l2norm over channels) or that run once on the frame: one call.
    case OpKind::kResizeBilinearScaled:
    case OpKind::kSpaceToDepth8:
    case OpKind::kSoftmaxHeatmap8:
    case OpKind::kL2NormChannels:
      return {};
    case OpKind::kLinear:  // no graph has one; the fine_matcher splits its rows itself
      return {};
  }
  return {};
}

const char* split_dim_name(SplitDim dim) {
  switch (dim) {
    case SplitDim::kNone: return "none";
    case SplitDim::kOutChannels: return "out_channels";
    case SplitDim::kChannels: return "channels";
    case SplitDim::kRows: return "rows";
    case SplitDim::kElements: return "elements";
  }
  return "none";
}

}  // namespace xfeat::codegen
