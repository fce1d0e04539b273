// How the generator shares each op among threads (codegen/emit/op_split.h) on the 480x360 graph:
// the direct 3x3 convolutions by output rows (a channel range would copy the whole input into its
// panels), the wide 1x1 layers by output channels, the Winograd layers by output tiles (per
// scratch slot; block5's 12 tiles by output channels), one-channel 1x1 heads by pixels, and
// the ops that ran on one thread (softmax heatmap, space_to_depth, l2norm, the frame's instance
// norm) split too; and the emitted calls pass the range to the kernel instead of offsetting
// channels.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "codegen/emit/cpp_emitter.h"
#include "codegen/emit/kernel_selection.h"
#include "codegen/emit/op_split.h"
#include "codegen/graph/graph.h"
#include "runtime/kernels/winograd_f4x4_3x3.h"

namespace xfeat::codegen {
namespace {

OpSplit split_of(const Graph& g, const Op& op) { return choose_split(g, op, select_kernel(g, op, Isa::kNeon)); }

std::map<std::string, OpSplit> splits_by_label(const Graph& g) {
  std::map<std::string, OpSplit> splits;
  for (const Op& op : g.ops) splits[op.layer.empty() ? g.buffers[op.output].name : op.layer] = split_of(g, op);
  return splits;
}

TEST(OpSplit, ConvolutionsTakeTheBetterBalancedDimension) {
  const Graph g = build_xfeat_graph(480, 360);
  const auto splits = splits_by_label(g);
  // The direct 3x3 kernels (block1's few channels, the stride-2 layers): rows; 1x1: channels.
  for (const char* rows : {"block1.0", "block1.1", "block1.2", "block1.3", "block3.0", "block4.0", "block5.0"})
    EXPECT_EQ(splits.at(rows).dim, SplitDim::kRows) << rows;
  for (const char* channels : {"block3.2", "block5.3", "keypoint_head.0"})
    EXPECT_EQ(splits.at(channels).dim, SplitDim::kOutChannels) << channels;
  // The Winograd layers (16+ channels, stride 1): output tiles, one arena scratch slot per range;
  // a channel range would transform the whole input on every thread. Block5 has 12 tiles, one GEMM
  // block: cut in 4-tile ranges, its narrow blocks would cost more than the repeated transform.
  EXPECT_EQ(splits.at("block5.1").dim, SplitDim::kOutChannels);
  for (const char* winograd : {"block2.0", "block2.1", "block3.1", "block4.1", "block_fusion.0"}) {
    EXPECT_EQ(splits.at(winograd).dim, SplitDim::kTiles) << winograd;
    EXPECT_EQ(splits.at(winograd).grain % kernels::winograd::kTileRangeGrain, 0) << winograd;
  }
  EXPECT_EQ(splits.at("block2.0").n, 22 * 30);  // 88 x 120 in 4x4 tiles
  EXPECT_EQ(splits.at("block2.0").grain, 168);  // ceil(660 / 4) rounded up to the GEMM's 4 tiles
  for (const char* pixels : {"keypoint_head.3", "heatmap_head.2", "skip1.1"})
    EXPECT_EQ(splits.at(pixels).dim, SplitDim::kPixels) << pixels;
  for (const Op& op : g.ops) {
    if (op.kind != OpKind::kConv3x3s1 && op.kind != OpKind::kConv3x3s2 && op.kind != OpKind::kConv1x1) continue;
    const KernelConfig& kernel = select_kernel(g, op, Isa::kNeon);
    const bool by_channels = split_of(g, op).dim == SplitDim::kOutChannels;
    if (kernel.split == SplitRule::kOutChannelsOrTilesPerScratchSlot) {
      const WinogradSplitWork w = winograd_split_work(g, op, kernel.grain);
      EXPECT_LE(by_channels ? w.by_channels : w.by_tiles, by_channels ? w.by_tiles : w.by_channels) << op.layer;
      continue;
    }
    const ConvSplitWork w = conv_split_work(g, op, kernel.grain);
    EXPECT_LE(by_channels ? w.by_channels : w.by_rows, by_channels ? w.by_rows : w.by_channels) << op.layer;
  }
}

TEST(OpSplit, OpsThatRanOnOneThreadAreSplit) {
  const Graph g = build_xfeat_graph(480, 360);
  const auto splits = splits_by_label(g);
  EXPECT_EQ(splits.at("heatmap").dim, SplitDim::kRows);
  EXPECT_EQ(splits.at("input_cells").dim, SplitDim::kRows);
  EXPECT_EQ(splits.at("descriptor_map").dim, SplitDim::kPixels);
  EXPECT_EQ(splits.at("input_normalized").dim, SplitDim::kBlocks);
}

TEST(OpSplit, RowSplitsPassTheRangeToTheKernel) {
  const Graph g = build_xfeat_graph(480, 360);
  PackedWeights weights;
  weights.isa = Isa::kNeon;
  weights.layers["block1.0"] = {0, 0};
  for (const Op& op : g.ops) {
    if (op.layer != "block1.0") continue;
    const std::string call = emit_parallel_kernel_call(g, op, weights);
    // Whole tensors, all 4 output channels, rows [b, e): no channel offsets.
    EXPECT_NE(call.find("pool.parallel_for(352, 1, "), std::string::npos) << call;
    EXPECT_NE(call.find(", 4, kWeights + 0, kWeights + 0, "), std::string::npos) << call;
    EXPECT_NE(call.find(", b, e);"), std::string::npos) << call;
    EXPECT_EQ(call.find(" + b"), std::string::npos) << call;
  }
}

// A Winograd tile split: every output channel, the kernel's tile range [b, e) of the whole
// tensors, and the range's arena scratch slot.
TEST(OpSplit, TileSplitsPassTheTileRangeAndSlotToTheKernel) {
  Graph g = build_xfeat_graph(480, 360);
  add_kernel_scratch(&g, Isa::kNeon);
  PackedWeights weights;
  weights.isa = Isa::kNeon;
  weights.layers["block2.0"] = {0, 0};
  for (const Op& op : g.ops) {
    if (op.layer != "block2.0") continue;
    const std::string call = emit_parallel_kernel_call(g, op, weights);
    EXPECT_NE(call.find("pool.parallel_for(660, 168, "), std::string::npos) << call;
    EXPECT_NE(call.find(", 24, kWeights + 0, kWeights + 0, "), std::string::npos) << call;
    EXPECT_NE(call.find(", b, e, at(arena, "), std::string::npos) << call;
    EXPECT_NE(call.find(" + (b / 168) * "), std::string::npos) << call;
    EXPECT_EQ(g.buffers[op.scratch].c, 4);
  }
}

}  // namespace
}  // namespace xfeat::codegen
