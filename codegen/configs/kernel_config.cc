#include "codegen/configs/kernel_config.h"

#include <cassert>
#include <iterator>

#include "runtime/kernels/winograd_f4x4_3x3.h"
#include "runtime/kernels/x86/kernels_avx512.h"

namespace xfeat::codegen {
namespace {

using kernels::WeightLayout;

constexpr const char* kGenericHeader = "runtime/kernels/generic/kernels.h";
constexpr const char* kNeonHeader = "runtime/kernels/arm/kernels_neon.h";
constexpr const char* kAvx512Header = "runtime/kernels/x86/kernels_avx512.h";

// Output channels per range of a convolution: a multiple of every conv kernel's output-channel
// block (generic: 4, runtime/kernels/generic/f32_conv*.cc; SIMD: the 8 of
// WeightLayout::kOutputBlocked8). A range then starts on a block boundary, so its weights and bias
// are the packed arrays offset by begin * (in_c * taps) and begin, in either layout, and each
// channel's tile is the one a single call would use.
constexpr int kConvChannelGrain = 8;
static_assert(kConvChannelGrain % 4 == 0, "generic conv kernels block 4 output channels");
static_assert(kConvChannelGrain % kernels::weight_layout_block(WeightLayout::kOutputBlocked8) == 0,
              "SIMD conv kernels read output-channel blocks of 8");
// Elements per range of elementwise ops: 16 floats, a 64-byte cache line (no two threads write
// one line) and a multiple of every vector width, so no range but the last has a tail.
constexpr int kElementGrain = 16;

// Winograd F(4x4, 3x3) serves the layers with at least this many input and output channels: there
// its transforms are a small part of the work (XFeat: block2 to block_fusion, 24 to 128 channels),
// and below it (block1's 1 to 8 channels, full resolution) the direct kernel's panels win.
constexpr int kWinogradMinChannels = 16;
bool winograd_serves(const LayerChannels& layer) {
  return layer.in_c >= kWinogradMinChannels && layer.out_c >= kWinogradMinChannels;
}
size_t winograd_scratch(const LayerChannels& layer) { return kernels::winograd::scratch_floats(layer.in_c); }
size_t winograd_scratch_avx512(const LayerChannels& layer) { return kernels::wino4x4_avx512_scratch_floats(layer.in_c); }

}  // namespace

const OpConfig kOpConfigs[] = {
    {OpKind::kU8ToF32, "u8_to_f32"},
    {OpKind::kResizeBilinear, "resize_bilinear"},
    {OpKind::kResizeBilinearScaled, "resize_bilinear_scaled"},
    {OpKind::kInstanceNorm, "instance_norm"},
    {OpKind::kConv3x3s1, "conv3x3s1p1"},
    {OpKind::kConv3x3s2, "conv3x3s2p1"},
    {OpKind::kConv1x1, "conv1x1"},
    {OpKind::kAvgPool4, "avgpool4x4s4"},
    {OpKind::kAdd, "add"},
    {OpKind::kSigmoid, "sigmoid"},
    {OpKind::kSpaceToDepth8, "space_to_depth8"},
    {OpKind::kSoftmaxHeatmap8, "softmax_heatmap8"},
    {OpKind::kL2NormChannels, "l2norm_channels"},
    {OpKind::kLinear, "linear"},
};
const size_t kOpConfigCount = std::size(kOpConfigs);

// Rows per op, the target ISAs' first and the generic specification last. Tiles are MR x NR
// (output channels x pixels; the linear GEMM: batch rows x outputs), or 0 x the elements per
// iteration of a vector loop. The scaled resize on the frame takes no sub-range: kNone. The linear is
// in no graph (the fine_matcher splits its rows itself).
const KernelConfig kKernelConfigs[] = {
    // op                           isa           function                                layout                          mr  nr  split                        grain              header
    {OpKind::kConv3x3s1, Isa::kNeon, "f32_conv3x3s1p1_wino4x4__neon_8x12", WeightLayout::kWinograd4x4Blocked8, 8, 12, SplitRule::kOutChannelsOrTilesPerScratchSlot, kConvChannelGrain, kNeonHeader, winograd_serves, winograd_scratch},
    {OpKind::kConv3x3s1, Isa::kNeon, "f32_conv3x3s1p1__neon_8x12", WeightLayout::kOutputBlocked8, 8, 12, SplitRule::kOutChannelsOrRows, kConvChannelGrain, kNeonHeader, nullptr, nullptr},
    {OpKind::kConv3x3s1, Isa::kAvx512, "f32_conv3x3s1p1_wino4x4__avx512f_16x16", WeightLayout::kWinograd4x4Blocked8, 16, 16, SplitRule::kOutChannelsOrTilesPerScratchSlot, kConvChannelGrain, kAvx512Header, winograd_serves, winograd_scratch_avx512},
    {OpKind::kConv3x3s1, Isa::kAvx512, "f32_conv3x3s1p1__avx512f_8x32", WeightLayout::kOutputBlocked8, 8, 32, SplitRule::kOutChannelsOrRows, kConvChannelGrain, kAvx512Header, nullptr, nullptr},
    {OpKind::kConv3x3s1, Isa::kGeneric, "f32_conv3x3s1p1__generic", WeightLayout::kOihw, 4, 1, SplitRule::kOutChannelsOrRows, kConvChannelGrain, kGenericHeader, nullptr, nullptr},

    {OpKind::kConv3x3s2, Isa::kNeon, "f32_conv3x3s2p1__neon_8x12", WeightLayout::kOutputBlocked8, 8, 12, SplitRule::kOutChannelsOrRows, kConvChannelGrain, kNeonHeader, nullptr, nullptr},
    {OpKind::kConv3x3s2, Isa::kAvx512, "f32_conv3x3s2p1__avx512f_8x32", WeightLayout::kOutputBlocked8, 8, 32, SplitRule::kOutChannelsOrRows, kConvChannelGrain, kAvx512Header, nullptr, nullptr},
    {OpKind::kConv3x3s2, Isa::kGeneric, "f32_conv3x3s2p1__generic", WeightLayout::kOihw, 4, 1, SplitRule::kOutChannelsOrRows, kConvChannelGrain, kGenericHeader, nullptr, nullptr},

    {OpKind::kConv1x1, Isa::kNeon, "f32_conv1x1__neon_8x12", WeightLayout::kOutputBlocked8, 8, 12, SplitRule::kOutChannelsOrRows, kConvChannelGrain, kNeonHeader, nullptr, nullptr},
    {OpKind::kConv1x1, Isa::kAvx512, "f32_conv1x1__avx512f_8x32", WeightLayout::kOutputBlocked8, 8, 32, SplitRule::kOutChannelsOrRows, kConvChannelGrain, kAvx512Header, nullptr, nullptr},
    {OpKind::kConv1x1, Isa::kGeneric, "f32_conv1x1__generic", WeightLayout::kOihw, 4, 1, SplitRule::kOutChannelsOrRows, kConvChannelGrain, kGenericHeader, nullptr, nullptr},

    {OpKind::kLinear, Isa::kNeon, "f32_linear__neon_8x8", WeightLayout::kOutputBlocked8, 8, 8, SplitRule::kNone, 1, kNeonHeader, nullptr, nullptr},
    {OpKind::kLinear, Isa::kGeneric, "f32_linear__generic", WeightLayout::kTransposed, 1, 1, SplitRule::kNone, 1, kGenericHeader, nullptr, nullptr},

    {OpKind::kSoftmaxHeatmap8, Isa::kNeon, "f32_softmax_heatmap8__neon_rr2_p5_x4", WeightLayout::kOihw, 0, 4, SplitRule::kCellRows, 1, kNeonHeader, nullptr, nullptr},
    {OpKind::kSoftmaxHeatmap8, Isa::kAvx512, "f32_softmax_heatmap8__avx512f_rr2_p5_scalef_x16", WeightLayout::kOihw, 0, 16, SplitRule::kCellRows, 1, kAvx512Header, nullptr, nullptr},
    {OpKind::kSoftmaxHeatmap8, Isa::kGeneric, "f32_softmax_heatmap8__generic", WeightLayout::kOihw, 0, 1, SplitRule::kCellRows, 1, kGenericHeader, nullptr, nullptr},

    {OpKind::kResizeBilinear, Isa::kNeon, "f32_resize_bilinear__neon_x4", WeightLayout::kOihw, 0, 4, SplitRule::kPlaneRowsOrChannels, 1, kNeonHeader, nullptr, nullptr},
    {OpKind::kResizeBilinear, Isa::kAvx512, "f32_resize_bilinear__avx512f_x16", WeightLayout::kOihw, 0, 16, SplitRule::kPlaneRowsOrChannels, 1, kAvx512Header, nullptr, nullptr},
    {OpKind::kResizeBilinear, Isa::kGeneric, "f32_resize_bilinear__generic", WeightLayout::kOihw, 0, 1, SplitRule::kPlaneRowsOrChannels, 1, kGenericHeader, nullptr, nullptr},
    {OpKind::kResizeBilinearScaled, Isa::kNeon, "f32_resize_bilinear_scaled__neon_x4", WeightLayout::kOihw, 0, 4, SplitRule::kNone, 1, kNeonHeader, nullptr, nullptr},
    {OpKind::kResizeBilinearScaled, Isa::kGeneric, "f32_resize_bilinear_scaled__generic", WeightLayout::kOihw, 0, 1, SplitRule::kNone, 1, kGenericHeader, nullptr, nullptr},

    {OpKind::kU8ToF32, Isa::kGeneric, "u8_to_f32__generic", WeightLayout::kOihw, 0, 1, SplitRule::kRows, 1, kGenericHeader, nullptr, nullptr},
    {OpKind::kInstanceNorm, Isa::kNeon, "f32_instance_norm__neon_x16", WeightLayout::kOihw, 0, 8, SplitRule::kPlaneBlocksOrChannels, 1, kNeonHeader, nullptr, nullptr},
    {OpKind::kInstanceNorm, Isa::kAvx512, "f32_instance_norm__avx512f_x32", WeightLayout::kOihw, 0, 32, SplitRule::kPlaneBlocksOrChannels, 1, kAvx512Header, nullptr, nullptr},
    {OpKind::kInstanceNorm, Isa::kGeneric, "f32_instance_norm__generic", WeightLayout::kOihw, 0, 1, SplitRule::kPlaneBlocksOrChannels, 1, kGenericHeader, nullptr, nullptr},
    {OpKind::kAvgPool4, Isa::kGeneric, "f32_avgpool4x4s4__generic", WeightLayout::kOihw, 0, 1, SplitRule::kPlaneRowsOrChannels, 1, kGenericHeader, nullptr, nullptr},
    {OpKind::kAdd, Isa::kNeon, "f32_add__neon_x16", WeightLayout::kOihw, 0, 16, SplitRule::kElements, kElementGrain, kNeonHeader, nullptr, nullptr},
    {OpKind::kAdd, Isa::kGeneric, "f32_add__generic", WeightLayout::kOihw, 0, 1, SplitRule::kElements, kElementGrain, kGenericHeader, nullptr, nullptr},
    {OpKind::kSigmoid, Isa::kGeneric, "f32_sigmoid__generic", WeightLayout::kOihw, 0, 1, SplitRule::kElements, kElementGrain, kGenericHeader, nullptr, nullptr},
    {OpKind::kSpaceToDepth8, Isa::kNeon, "f32_space_to_depth8__neon_x4", WeightLayout::kOihw, 0, 4, SplitRule::kCellRows, 1, kNeonHeader, nullptr, nullptr},
    {OpKind::kSpaceToDepth8, Isa::kAvx512, "f32_space_to_depth8__avx512f_x16", WeightLayout::kOihw, 0, 16, SplitRule::kCellRows, 1, kAvx512Header, nullptr, nullptr},
    {OpKind::kSpaceToDepth8, Isa::kGeneric, "f32_space_to_depth8__generic", WeightLayout::kOihw, 0, 1, SplitRule::kCellRows, 1, kGenericHeader, nullptr, nullptr},
    {OpKind::kL2NormChannels, Isa::kNeon, "f32_l2norm_channels__neon_x16", WeightLayout::kOihw, 0, 16, SplitRule::kPixels, kPixelGrain, kNeonHeader, nullptr, nullptr},
    {OpKind::kL2NormChannels, Isa::kGeneric, "f32_l2norm_channels__generic", WeightLayout::kOihw, 0, 1, SplitRule::kPixels, kPixelGrain, kGenericHeader, nullptr, nullptr},
};
const size_t kKernelConfigCount = std::size(kKernelConfigs);

const char* op_name(OpKind kind) {
  for (const OpConfig& c : kOpConfigs)
    if (c.op == kind) return c.name;
  return "?";
}

const KernelConfig& kernel_config(OpKind op, Isa isa, const LayerChannels& layer) {
  const KernelConfig* fallback = nullptr;
  for (const KernelConfig& c : kKernelConfigs) {
    if (c.op != op || (c.serves && !c.serves(layer))) continue;
    if (c.isa == isa) return c;
    if (c.isa == Isa::kGeneric && !fallback) fallback = &c;
  }
  assert(fallback && "every op has a generic row");
  return *fallback;
}

}  // namespace xfeat::codegen
