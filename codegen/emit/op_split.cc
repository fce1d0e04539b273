#include "codegen/emit/op_split.h"

#include <algorithm>

#include "runtime/kernels/generic/kernels.h"
#include "runtime/kernels/winograd_f4x4_3x3.h"

namespace xfeat::codegen {
namespace {

// Units a thread gets at most when parallel_for cuts `units` into kSplitThreads chunks
// (ThreadPool::chunk: floor boundaries, so the largest chunk is the ceiling).
long long busiest_units(long long units) {
  const long long chunks = std::min<long long>(kSplitThreads, units);
  return (units + chunks - 1) / chunks;
}

long long round_up(long long v, long long step) { return (v + step - 1) / step * step; }

// A direct 3x3 kernel's panel copy per float, in its multiply-adds: at one thread the NEON panels
// took 5.7 (stride 1) and 8.8 (stride 2) estimated A53 cycles per copied float, the tiles 0.48 per
// multiply-add (block3.0), so 12 to 18.
constexpr double kPanelCopyMacs = 15.0;

// The input transform's cost per transformed float (V), in GEMM multiply-adds: at one thread the
// NEON kernel's row copies and transforms took 28.0M estimated A53 cycles for 2.6M floats of V, its
// GEMM and output transform 69.0M for 129M multiply-adds (bench/README.md, "Winograd 3x3").
constexpr double kInputTransformMacs = 20.0;

// A GEMM block of the 8 x 12 register tile costs as much as this many more tiles than it holds:
// its weight loads and stores, shared among fewer tiles in a narrow block. Fitted to the A53
// estimate of block5 (12 tiles) at 4 threads: its 4-tile ranges took 1.85 times the cycles per
// tile of one 12-tile block.
constexpr double kGemmBlockOverheadTiles = 9.0;

// The GEMM and output transform of `tiles` consecutive tiles, in tiles of a full block's cost:
// blocks of kBlockTiles, the last one 4, 8 or 12 wide.
double gemm_tiles(long long tiles) {
  namespace wino = kernels::winograd;
  const double full_block = wino::kBlockTiles + kGemmBlockOverheadTiles;
  const long long blocks = tiles / wino::kBlockTiles, rest = tiles % wino::kBlockTiles;
  double cost = blocks * full_block;
  if (rest > 0) cost += round_up(rest, wino::kTileRangeGrain) + kGemmBlockOverheadTiles;
  return cost * wino::kBlockTiles / full_block;
}

}  // namespace

WinogradSplitWork winograd_split_work(const Graph& g, const Op& op, int channel_grain) {
  namespace wino = kernels::winograd;
  const Buffer& out = g.buffers[op.output];
  const int in_c = g.buffers[op.inputs[0]].c;
  const int tiles = wino::tile_count(out.h, out.w);
  const double gemm = static_cast<double>(wino::kPositions) * in_c * out.c;  // per tile
  const double transform = kInputTransformMacs * wino::kPositions * in_c;    // per tile
  WinogradSplitWork w;
  // At most kScratchSlots ranges: the grain of each dimension rounded up to make it so. The output
  // transform (per tile and output channel) is shared alike by both and left out.
  w.channel_grain = static_cast<int>(round_up((out.c + kScratchSlots - 1) / kScratchSlots, channel_grain));
  const long long tile_units = (tiles + wino::kTileRangeGrain - 1) / wino::kTileRangeGrain;
  w.tile_grain = static_cast<int>((tile_units + kScratchSlots - 1) / kScratchSlots * wino::kTileRangeGrain);
  const long long busiest_tiles = std::min<long long>(tiles, w.tile_grain);
  w.by_channels = gemm_tiles(tiles) * gemm * std::min(out.c, w.channel_grain) / out.c +
                  round_up(tiles, wino::kTileRangeGrain) * transform;
  w.by_tiles = gemm_tiles(busiest_tiles) * gemm + round_up(busiest_tiles, wino::kTileRangeGrain) * transform;
  return w;
}

ConvSplitWork conv_split_work(const Graph& g, const Op& op, int channel_grain) {
  const Buffer& out = g.buffers[op.output];
  const Buffer& in = g.buffers[op.inputs[0]];
  const double macs = static_cast<double>(op.macs);
  // The 3x3 kernels copy three input rows of every input channel per output row into their panel
  // (neon_conv3x3_panel.h, avx512_conv3x3_rows.h): in_c * 3 floats per output pixel, costed
  // kPanelCopyMacs each. A 1x1 kernel reads its input in place.
  const double pack = op.kind == OpKind::kConv1x1 ? 0.0 : kPanelCopyMacs * 3.0 * in.c * out.h * out.w;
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
    case SplitRule::kOutChannelsOrTilesPerScratchSlot: {
      const WinogradSplitWork w = winograd_split_work(g, op, kernel.grain);
      if (w.by_channels <= w.by_tiles) return {SplitDim::kOutChannels, out.c, w.channel_grain};
      return {SplitDim::kTiles, kernels::winograd::tile_count(out.h, out.w), w.tile_grain};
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
    case SplitDim::kTiles: return "tiles";
  }
  return "none";
}

}  // namespace xfeat::codegen
