// The kernel configuration table: everything the generator, the tests and `xfeat bench` know about
// one op on one ISA, in one row (XNNPACK's src/configs/*-config.c and struct xnn_gemm_config, see
// STYLE.md §5): the op's name, the kernel function, the weight layout it reads, its register tile,
// how threads split it, the scratch it needs and which layers it serves.
//
// Adding a kernel is one row in kernel_config.cc (plus its files under runtime/kernels/ and its
// test); adding an op is one OpKind, one row in kOpConfigs and its kernel rows. The generator reads
// the table only through kernel_config() (codegen/emit/kernel_selection.h names the emitter's
// side, codegen/emit/op_split.h the split), so the packed weights, the emitted call, the thread
// split and the plan report cannot disagree.
//
// Selection rule (ncnn's fallback): the first row for (op, ISA) whose `serves` accepts the layer
// wins; every op has a generic row, which runs on any ISA when no row of the target ISA serves it.
// The choice depends on the op, the ISA and the layer's channel counts, never on the frame size,
// so one packed weight array serves every graph of a build (sparse and dense, every size).
//
// Dependency-free (the graph's OpKind and runtime/kernels/weight_layout.h only), so cross builds
// and the kernel tests link it too.
#pragma once

#include <cstddef>

#include "codegen/graph/graph.h"
#include "runtime/kernels/weight_layout.h"

namespace xfeat::codegen {

enum class Isa {
  kGeneric,  // portable C++: the specification kernels only
  kNeon,     // aarch64 AdvSIMD (ARMv8.0: Cortex-A53): runtime/kernels/arm/
  kAvx512,   // x86-64 AVX-512F: runtime/kernels/x86/, for development and test hosts
};

// How the generated code shares one call among the pool's threads (codegen/emit/op_split.cc turns
// a rule and the op's shapes into an OpSplit; the emitter offsets the pointers per range).
enum class SplitRule {
  kNone,                 // one call on the calling thread (kernels that take no sub-range)
  kOutChannels,          // a range of output channels; weights and bias offset with it
  kChannels,             // a range of channels of a per-channel op; one call when there is one channel
  kRows,                 // output rows of a single plane
  kElements,             // the flat tensor, for elementwise ops
  kPlaneRowsOrChannels,  // pooling, resize: output rows of a single plane, channels of several
  // Winograd: output channels or output tiles (winograd::tile_count, every channel), whichever
  // balances better (codegen/emit/op_split.h, winograd_split_work), in at most kScratchSlots ranges
  // (grain rounded up to make it so): kernels with arena scratch, one slot per range (range b's slot
  // is b / grain, whatever the thread count).
  kOutChannelsOrTilesPerScratchSlot,
  // Kernels that take a row (pixel) range of the whole tensors as arguments:
  kOutChannelsOrRows,     // convolutions: output channels, or output rows (1x1: pixels) where that
                          // balances better (codegen/emit/op_split.h, conv_split_work)
  kCellRows,              // rows of the 8x8-cell grid (space_to_depth8's output, softmax_heatmap8's input)
  kPixels,                // pixels of every channel (l2norm over channels)
  kPlaneBlocksOrChannels, // instance norm: one plane in passes over fixed pixel blocks, else channels
};

// Scratch slots of a kOutChannelsOrTilesPerScratchSlot op: the most threads that run it at once (four
// Cortex-A53 cores); a larger pool leaves its other threads idle at that op.
constexpr int kScratchSlots = 4;

// Pixels per range of a pixel split (a 1x1 convolution's, l2norm's, the normalisation pass of an
// instance norm): a multiple of both main conv tiles (NEON 12, AVX-512 32 pixels) and of 16 floats
// (a cache line), so only the last range has tile tails.
constexpr int kPixelGrain = 96;

// What a row may depend on: the layer's channel counts (0 for weightless ops).
struct LayerChannels {
  int in_c = 0, out_c = 0;
};

struct KernelConfig {
  OpKind op;
  Isa isa;
  const char* function;          // in namespace xfeat::kernels, e.g. "f32_conv1x1__neon_8x12"
  kernels::WeightLayout layout;  // of the weights and bias it reads (kOihw for weightless ops)
  int tile_mr, tile_nr;          // register tile: output channels x pixels (0 x elements per step: not a tile)
  SplitRule split;
  int grain;                     // split boundaries are multiples of this
  const char* header;            // the declaring header, #included by the generated graph
  // Which layers the row serves (nullptr: all); rows failing it fall through to the next row.
  bool (*serves)(const LayerChannels& layer);
  // Floats of arena scratch one call needs (nullptr: none); the kernel takes it as its last argument.
  size_t (*scratch_floats)(const LayerChannels& layer);
};

// Per op: its name in reports, kernel names and plan.json ("conv3x3s1p1").
struct OpConfig {
  OpKind op;
  const char* name;
};

extern const OpConfig kOpConfigs[];
extern const size_t kOpConfigCount;
extern const KernelConfig kKernelConfigs[];
extern const size_t kKernelConfigCount;

// The row that runs `op` for `layer` on `isa` (the selection rule above). Every OpKind has one.
const KernelConfig& kernel_config(OpKind op, Isa isa, const LayerChannels& layer = {});

}  // namespace xfeat::codegen
