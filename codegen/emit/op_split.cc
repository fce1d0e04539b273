#include "codegen/emit/op_split.h"

#include <algorithm>

#include "runtime/kernels/generic/kernels.h"

namespace xfeat::codegen {
namespace {

// Units a thread gets at most when parallel_for cuts `units` into kSplitThreads chunks
// (ThreadPool::chunk: floor boundaries, so the largest chunk is the ceiling).
long long busiest_units(long long units) {
  const long long chunks = std::min<long long>(kSplitThreads, units);
  return (units + chunks - 1) / chunks;
}

}  // namespace

ConvSplitWork conv_split_work(const Graph& g, const Op& op, int channel_grain) {
  const Buffer& out = g.buffers[op.output];
  const Buffer& in = g.buffers[op.inputs[0]];
  const double macs = static_cast<double>(op.macs);
  // The 3x3 kernels copy three input rows of every input channel per output row into their panel
  // (neon_conv3x3_panel.h, avx512_conv3x3_rows.h): in_c * 3 floats per output pixel, costed as
  // one multiply-add each. A 1x1 kernel reads its input in place.
  const double pack = op.kind == OpKind::kConv1x1 ? 0.0 : 3.0 * in.c * out.h * out.w;
  const long long channel_units = (out.c + channel_grain - 1) / channel_grain;
  ConvSplitWork w;
  // A channel range computes its channels' share of the multiply-adds and packs the whole input.
  w.by_channels = macs * std::min<double>(out.c, busiest_units(channel_units) * channel_grain) / out.c + pack;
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

OpSplit choose_split(const Graph& g, const Op& op, const KernelConfig& kernel) {
  const Buffer& out = g.buffers[op.output];
  const Buffer* in = op.inputs[0] == kFrameInput ? nullptr : &g.buffers[op.inputs[0]];
  switch (kernel.split) {
    case SplitRule::kNone:
      return {};
    case SplitRule::kOutChannels:
      return {SplitDim::kOutChannels, out.c, kernel.grain};
    case SplitRule::kOutChannelsOrRows: {
      const ConvSplitWork w = conv_split_work(g, op, kernel.grain);
      if (w.by_channels <= w.by_rows) return {SplitDim::kOutChannels, out.c, kernel.grain};
      if (op.kind == OpKind::kConv1x1) return {SplitDim::kPixels, out.h * out.w, kPixelGrain};
      return {SplitDim::kRows, out.h, 1};
    }
    case SplitRule::kChannels:
      if (in && in->c > 1) return {SplitDim::kChannels, in->c, kernel.grain};
      return {};
    case SplitRule::kRows:
      return {SplitDim::kRows, out.h, kernel.grain};
    case SplitRule::kElements:
      return {SplitDim::kElements, out.c * out.h * out.w, kernel.grain};
    case SplitRule::kPlaneRowsOrChannels:
      // One plane (the frame's skip branch): by output rows, each reading its own input rows.
      if (in && in->c == 1) return {SplitDim::kRows, out.h, kernel.grain};
      return {SplitDim::kChannels, out.c, kernel.grain};
    case SplitRule::kOutChannelsPerScratchSlot: {
      const int per_slot = (out.c + kScratchSlots - 1) / kScratchSlots;
      return {SplitDim::kOutChannels, out.c, (per_slot + kernel.grain - 1) / kernel.grain * kernel.grain};
    }
    case SplitRule::kCellRows:
      return {SplitDim::kRows, std::min(in->h, out.h), kernel.grain};
    case SplitRule::kPixels:
      return {SplitDim::kPixels, out.h * out.w, kernel.grain};
    case SplitRule::kPlaneBlocksOrChannels:
      if (in->c == 1) return {SplitDim::kBlocks, kernels::instance_norm_blocks(in->h * in->w), 1};
      return {SplitDim::kChannels, in->c, kernel.grain};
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
