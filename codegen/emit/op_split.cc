#include "codegen/emit/op_split.h"

namespace xfeat::codegen {

OpSplit choose_split(const Graph& g, const Op& op, const KernelConfig& kernel) {
  const Buffer& out = g.buffers[op.output];
  const Buffer* in = op.inputs[0] == kFrameInput ? nullptr : &g.buffers[op.inputs[0]];
  switch (kernel.split) {
    case SplitRule::kNone:
      return {};
    case SplitRule::kOutChannels:
      return {SplitDim::kOutChannels, out.c, kernel.grain};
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
