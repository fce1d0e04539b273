#include "codegen/emit/op_split.h"

#include <algorithm>

#include "runtime/kernels/generic/kernels.h"
#include "runtime/kernels/weight_layout.h"

namespace xfeat::codegen {

static_assert(kConvChannelGrain % 4 == 0, "generic conv kernels block 4 output channels");
static_assert(kConvChannelGrain % kernels::weight_layout_block(kernels::WeightLayout::kOutputBlocked8) == 0,
              "NEON conv kernels read output-channel blocks of 8");

namespace {

// Units a thread gets at most when parallel_for cuts `units` into kSplitThreads chunks
// (ThreadPool::chunk: floor boundaries, so the largest chunk is the ceiling).
long long busiest_units(long long units) {
  const long long chunks = std::min<long long>(kSplitThreads, units);
  return (units + chunks - 1) / chunks;
}

}  // namespace

ConvSplitWork conv_split_work(const Graph& g, const Op& op) {
  const Buffer& out = g.buffers[op.output];
  const Buffer& in = g.buffers[op.inputs[0]];
  const double macs = static_cast<double>(op.macs);
  // The 3x3 kernels copy three input rows of every input channel per output row into their panel
  // (neon_conv3x3_panel.h, avx512_conv3x3_rows.h): in_c * 3 floats per output pixel, costed as
  // one multiply-add each. A 1x1 kernel reads its input in place.
  const double pack = op.kind == OpKind::kConv1x1 ? 0.0 : 3.0 * in.c * out.h * out.w;
  const long long channel_units = (out.c + kConvChannelGrain - 1) / kConvChannelGrain;
  ConvSplitWork w;
  // A channel range computes its channels' share of the multiply-adds and packs the whole input.
  w.by_channels = macs * std::min<double>(out.c, busiest_units(channel_units) * kConvChannelGrain) / out.c + pack;
  if (op.kind == OpKind::kConv1x1) {
    const long long pixels = static_cast<long long>(out.h) * out.w;
    const long long units = (pixels + kPixelGrain - 1) / kPixelGrain;
    w.by_rows = macs * std::min<double>(pixels, busiest_units(units) * kPixelGrain) / pixels;
  } else {
    // A row range packs its rows only (the halo rows it re-reads are not counted).
    w.by_rows = (macs + pack) * busiest_units(out.h) / out.h;
  }
  return w;
}

OpSplit choose_split(const Graph& g, const Op& op) {
  const Buffer& out = g.buffers[op.output];
  const Buffer* in = op.inputs[0] == kFrameInput ? nullptr : &g.buffers[op.inputs[0]];
  switch (op.kind) {
    case OpKind::kConv3x3s1:
    case OpKind::kConv3x3s2:
    case OpKind::kConv1x1: {
      const ConvSplitWork w = conv_split_work(g, op);
      if (w.by_channels <= w.by_rows) return {SplitDim::kOutChannels, out.c, kConvChannelGrain};
      if (op.kind == OpKind::kConv1x1) return {SplitDim::kPixels, out.h * out.w, kPixelGrain};
      return {SplitDim::kRows, out.h, 1};
    }
    case OpKind::kU8ToF32:
      return {SplitDim::kRows, out.h, 1};
    case OpKind::kAdd:
    case OpKind::kSigmoid:
      return {SplitDim::kElements, out.c * out.h * out.w, kElementGrain};
    case OpKind::kAvgPool4:
      // One plane (the frame's skip branch): by output rows, each reading its own 4 input rows.
      if (in->c == 1) return {SplitDim::kRows, out.h, 1};
      return {SplitDim::kChannels, out.c, 1};
    case OpKind::kInstanceNorm:
      if (in->c == 1) return {SplitDim::kBlocks, kernels::instance_norm_blocks(in->h * in->w), 1};
      return {SplitDim::kChannels, in->c, 1};
    case OpKind::kResizeBilinear:
      if (in->c > 1) return {SplitDim::kChannels, in->c, 1};
      return {};
    // Cell rows, whichever the kernel's range counts (space_to_depth8: of its output, softmax:
    // of its 65-channel input).
    case OpKind::kSpaceToDepth8:
      return {SplitDim::kRows, out.h, 1};
    case OpKind::kSoftmaxHeatmap8:
      return {SplitDim::kRows, in->h, 1};
    case OpKind::kL2NormChannels:
      return {SplitDim::kPixels, in->h * in->w, kPixelGrain};
    case OpKind::kResizeBilinearScaled:  // runs once on the frame (dense graphs only)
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
    case SplitDim::kPixels: return "pixels";
    case SplitDim::kElements: return "elements";
    case SplitDim::kBlocks: return "blocks";
  }
  return "none";
}

}  // namespace xfeat::codegen
