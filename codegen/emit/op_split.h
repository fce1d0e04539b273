// How the generated code shares one op among the threads of the runtime's ThreadPool: which
// dimension is cut into contiguous ranges, and at what granularity, by the split rule and grain of
// the op's kernel configuration (codegen/configs/kernel_config.h). Convolutions are cut by output
// channels or by output rows (1x1: pixels), whichever balances kSplitThreads threads better
// (conv_split_work): a channel range reads (and the 3x3 kernels pack) the whole input, a row range
// only its rows and their halo, so rows also avoid repeating the packing on every thread; the
// Winograd convolutions likewise by output channels or by output tiles (winograd_split_work), a
// tile range transforming only its tiles' input. Kernels that take a row (pixel, tile) range get it
// as arguments on the whole tensors; the others get offset pointers. The emitter turns a split op
// into `pool.parallel_for(n, grain, [&](int b, int e) { kernel(range [b, e)); })`, a sub-call of
// the same kernel with offset pointers, so every element is computed by the same code whatever
// the thread count: results are bit-identical at 1, 2, 3 or 4 threads.
#pragma once

#include "codegen/configs/kernel_config.h"
#include "codegen/graph/graph.h"

namespace xfeat::codegen {

enum class SplitDim {
  kNone,         // one call on the calling thread (ops whose kernels take no sub-range)
  kOutChannels,  // convolutions: a range of output channels, weights and bias offset with it
  kChannels,     // per-channel ops (resize, instance norm, pooling of several channels)
  kRows,         // output rows: of a single plane (the frame conversion, pooling of one channel), or
                 // of every channel (3x3 convolutions, whose kernels take a row range)
  kPixels,       // pixels of every channel (1x1 convolutions, whose kernels take a pixel range)
  kElements,     // elementwise ops over the flat tensor
  kBlocks,       // a 1-channel instance norm: its sums over fixed blocks of pixels, then its pixels
                 // (kernels.h, f32_instance_norm_partials__generic)
  kTiles,        // Winograd convolutions: a range of 4x4 output tiles (winograd::tile_count) of
                 // every channel, whose kernels transform only those tiles' input
};

struct OpSplit {
  SplitDim dim = SplitDim::kNone;
  int n = 0;      // the split dimension's extent
  int grain = 1;  // range boundaries are multiples of this (except n)
  bool split() const { return dim != SplitDim::kNone; }
};

// The thread count a convolution's split is chosen for (the four cores of a Cortex-A53 board):
// whichever of output channels and output rows (pixels) leaves the busiest of these threads the
// least work. Any thread count gives the same bits; this only sets what balances best.
constexpr int kSplitThreads = 4;

// The split of `op` run by `kernel` (its row of the table: select_kernel).
OpSplit choose_split(const Graph& g, const Op& op, const KernelConfig& kernel);

// A convolution's work on the busiest of kSplitThreads threads, in multiply-adds (the panel
// packing of 3x3 kernels counted as 15 per copied float, op_split.cc), split by output channels (ranges of
// `channel_grain`) or by output rows (1x1: pixels). SplitRule::kOutChannelsOrRows takes the
// smaller; ties go to channels.
struct ConvSplitWork {
  double by_channels = 0, by_rows = 0;
};
ConvSplitWork conv_split_work(const Graph& g, const Op& op, int channel_grain);
// A Winograd convolution's two splits (SplitRule::kOutChannelsOrTilesPerScratchSlot), each in at
// most kScratchSlots ranges of `*_grain`, and the busiest thread's work under each, in GEMM
// multiply-adds (a narrow GEMM block costed above its tiles, op_split.cc). A channel range
// transforms the input of every tile, a tile range only its own tiles', so tiles win unless the
// layer has too few tiles to fill a 12-tile block per slot (XFeat's block5).
// choose_split takes the smaller; ties go to channels.
struct WinogradSplitWork {
  int channel_grain = 0, tile_grain = 0;
  double by_channels = 0, by_tiles = 0;
};
WinogradSplitWork winograd_split_work(const Graph& g, const Op& op, int channel_grain);

// "out_channels", "channels", "rows", "pixels", "elements", "blocks", "tiles", "none"
const char* split_dim_name(SplitDim dim);

}  // namespace xfeat::codegen
