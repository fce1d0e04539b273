// The SIMD convolution kernels (blocked_conv_kernels.h: NEON on aarch64, AVX-512 on x86-64) against
// the generic ones (the specification), each set of this target in turn: every tail of the
// register tiles (output channels % 8 and the half blocks; output columns past a multiple of the
// tile width, 12 for NEON and 16 or 32 for AVX-512, exact or partial; pixels past the 1x1 tiles), odd
// heights, rows wider than one packed segment, more input channels than one panel chunk, each
// clamp mode, and every convolution of XFeat at its real shape. Tolerance and parameters on
// failure: blocked_conv_tester.h.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "codegen/model/xfeat_architecture.h"
#include "tests/kernels/blocked_conv_tester.h"

namespace xfeat::kernels {
namespace {

using testing::BlockedConvKernels;
using testing::BlockedConvTester;

class BlockedConv : public ::testing::TestWithParam<BlockedConvKernels> {
 protected:
  BlockedConvTester tester() const { return BlockedConvTester(GetParam()); }
};

constexpr int kHeights[] = {1, 2, 3, 5, 8};
// Output widths: stride 1 every 3x3 tail of both tile widths (NEON: 1-11 past a multiple of 12, 4
// and 8 exact; AVX-512: 1-16 and 17-31 past a multiple of 32); stride 2 reaches output widths
// 1-13, 16, 17, 20, 24, 25, 32, 33 and 48 from odd and even inputs.
constexpr int kWidthsS1[] = {1, 2, 3, 4, 5, 8, 9, 12, 13, 16, 17, 20, 23, 24, 25, 31, 32, 33, 47, 48, 49, 64, 65};
constexpr int kWidthsS2[] = {1, 2, 3, 5, 7, 8, 9, 15, 16, 17, 23, 24, 25, 31, 33, 40, 47, 49, 63, 65, 96};
// (in_c, out_c): out_c % 8 = 0..7 all appear, and out_c > 8 with and without a partial block.
constexpr int kChannels[][2] = {{1, 1}, {1, 4}, {3, 5}, {4, 8}, {8, 3}, {13, 13}, {2, 17}, {9, 16},
                                {24, 24}, {5, 6}, {3, 2}, {7, 7}};

template <size_t n>
void sweep_3x3(const BlockedConvKernels& kernels, int stride, const int (&widths)[n]) {
  for (int h : kHeights) {
    for (int w : widths) {
      for (const auto& c : kChannels) {
        BlockedConvTester(kernels).kernel_size(3).stride(stride).in_c(c[0]).out_c(c[1]).h(h).w(w).Test();
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
  }
}

TEST_P(BlockedConv, Conv3x3s1AllTileTails) { sweep_3x3(GetParam(), 1, kWidthsS1); }
TEST_P(BlockedConv, Conv3x3s2AllTileTails) { sweep_3x3(GetParam(), 2, kWidthsS2); }

// Wide rows run as several column segments (NEON: 120 output columns at stride 1, 60 at stride 2;
// AVX-512: 256 at both); more input channels than the 64 KiB panel holds as several chunks, partial
// sums reloaded from the output.
TEST_P(BlockedConv, Conv3x3s1SegmentsAndChunks) {
  tester().stride(1).in_c(2).out_c(5).h(3).w(481).relu().Test();
  tester().stride(1).in_c(50).out_c(13).h(4).w(131).Test();
  tester().stride(1).in_c(100).out_c(9).h(3).w(60).Test();
  tester().stride(1).in_c(130).out_c(11).h(2).w(120).relu().Test();
  tester().stride(1).in_c(23).out_c(8).h(2).w(250).clamp(-0.5f, 0.75f).Test();
}
TEST_P(BlockedConv, Conv3x3s2SegmentsAndChunks) {
  tester().stride(2).in_c(2).out_c(5).h(3).w(481).relu().Test();
  tester().stride(2).in_c(50).out_c(13).h(5).w(263).Test();
  tester().stride(2).in_c(64).out_c(9).h(4).w(120).Test();
  tester().stride(2).in_c(23).out_c(8).h(3).w(130).clamp(-0.5f, 0.75f).Test();
  tester().stride(2).in_c(3).out_c(6).h(3).w(501).relu().Test();
}

TEST_P(BlockedConv, Conv3x3FusedClamp) {
  for (int stride : {1, 2}) {
    for (int w : {2, 13, 16}) {
      tester().stride(stride).in_c(5).out_c(11).h(7).w(w).relu().Test();
      tester().stride(stride).in_c(5).out_c(11).h(7).w(w).clamp(-0.5f, 0.75f).Test();
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST_P(BlockedConv, Conv1x1AllTileTails) {
  // pixels % 12 = 0..11 and % 32 = 0..31, below and above one chunk of 96.
  for (int pixels : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 16, 17, 22, 23, 24, 25, 31, 32, 33, 47, 63, 64, 65, 95, 96, 97, 100, 165, 203}) {
    for (const auto& c : {std::pair{1, 1}, std::pair{1, 24}, std::pair{2, 7}, std::pair{3, 9}, std::pair{64, 1},
                          std::pair{64, 65}, std::pair{65, 16}, std::pair{128, 64}, std::pair{5, 3}}) {
      tester().kernel_size(1).in_c(c.first).out_c(c.second).h(1).w(pixels).Test();
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST_P(BlockedConv, Conv1x1FusedClamp) {
  tester().kernel_size(1).in_c(9).out_c(13).h(3).w(29).relu().Test();
  tester().kernel_size(1).in_c(9).out_c(13).h(3).w(29).clamp(-0.5f, 0.75f).Test();
}

// Row (3x3) and pixel (1x1) ranges, as the graph's splits call them: the same bits as one call,
// across segments, tile tails and partial output blocks.
TEST_P(BlockedConv, RangesMatchOneCall) {
  for (int ranges : {2, 3, 5}) {
    tester().kernel_size(3).stride(1).in_c(5).out_c(12).h(13).w(137).relu().ranges(ranges).Test();
    tester().kernel_size(3).stride(2).in_c(5).out_c(12).h(13).w(137).relu().ranges(ranges).Test();
    tester().kernel_size(1).in_c(9).out_c(13).h(7).w(41).ranges(ranges).Test();
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// Every convolution of one 480x352 XFeat forward pass (the 360-row frame resized to a multiple of
// 32), unclamped so negative sums are compared too. Sizes follow the strides in backbone_layers()
// order (skip1.1 comes after block1 and runs at its output size, the 4x4-pooled input), except
// that block_fusion and the heads run at block3's output size, as in xfeat_layers_test.cc.
TEST_P(BlockedConv, XFeatConvShapesMatchGeneric) {
  int h = 352, w = 480, eighth_h = 0, eighth_w = 0;
  for (const codegen::LayerSpec& spec : codegen::backbone_layers()) {
    if (spec.name == "block_fusion.0") h = eighth_h, w = eighth_w;
    tester()
        .label(spec.name)
        .kernel_size(spec.kernel)
        .stride(spec.stride)
        .in_c(spec.in_c)
        .out_c(spec.out_c)
        .h(h)
        .w(w)
        .Test();
    if (::testing::Test::HasFatalFailure()) return;
    if (spec.stride == 2) h = (h + 1) / 2, w = (w + 1) / 2;
    if (spec.name == "block3.2") eighth_h = h, eighth_w = w;
  }
}

// One instance per kernel set of this target (none on a CPU without them: nothing to compare).
INSTANTIATE_TEST_SUITE_P(Simd, BlockedConv, ::testing::ValuesIn(testing::blocked_conv_kernel_sets()),
                         [](const ::testing::TestParamInfo<BlockedConvKernels>& param) { return std::string(param.param.isa); });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(BlockedConv);

}  // namespace
}  // namespace xfeat::kernels
