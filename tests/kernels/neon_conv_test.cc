// The NEON convolution kernels against the generic ones (the specification), aarch64 only: every
// tail of the register tiles (output channels % 8; output columns % 12 of the 3x3 kernels, each
// tail tile 4, 8 or 12 wide, exact or through the stack tile, and the 4-row tiles of a block with
// at most 4 valid channels; pixels % 12 of the 1x1 GEMM and its 8x8 / 8x4 / 8x1 tails), odd
// heights, rows wider than one packed segment, more input channels than one panel chunk, each
// clamp mode, and every convolution of XFeat at its real shape. Tolerance and parameters on
// failure: neon_conv_tester.h.
#include <gtest/gtest.h>

#include <string>

#include "codegen/model/xfeat_architecture.h"
#include "tests/kernels/neon_conv_tester.h"

namespace xfeat::kernels {
namespace {

using testing::NeonConvTester;

constexpr int kHeights[] = {1, 2, 3, 5, 8};
// Output widths: stride 1 every 3x3 tail (1-11 past a multiple of 12, 4 and 8 exact); stride 2
// reaches output widths 1-13, 17, 20 and 24 from odd and even inputs.
constexpr int kWidthsS1[] = {1, 2, 3, 4, 5, 8, 9, 12, 13, 16, 17, 20, 23, 25};
constexpr int kWidthsS2[] = {1, 2, 3, 5, 7, 8, 9, 15, 16, 17, 23, 24, 25, 33, 40, 47};
// (in_c, out_c): out_c % 8 = 0..7 all appear, and out_c > 8 with and without a partial block.
constexpr int kChannels[][2] = {{1, 1}, {1, 4}, {3, 5}, {4, 8}, {8, 3}, {13, 13}, {2, 17}, {9, 16},
                                {24, 24}, {5, 6}, {3, 2}, {7, 7}};

template <size_t n>
void sweep_3x3(int stride, const int (&widths)[n]) {
  for (int h : kHeights) {
    for (int w : widths) {
      for (const auto& c : kChannels) {
        NeonConvTester().kernel_size(3).stride(stride).in_c(c[0]).out_c(c[1]).h(h).w(w).Test();
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
  }
}

TEST(F32Conv3x3s1p1Neon8x12, AllTileTails) { sweep_3x3(1, kWidthsS1); }
TEST(F32Conv3x3s2p1Neon8x12, AllTileTails) { sweep_3x3(2, kWidthsS2); }

// Wide rows run as several column segments (120 output columns at stride 1, 60 at stride 2); more
// input channels than the 64 KiB panel holds (44 at a full segment) as several chunks, partial
// sums reloaded from the output.
TEST(F32Conv3x3s1p1Neon8x12, SegmentsAndChunks) {
  NeonConvTester().stride(1).in_c(2).out_c(5).h(3).w(481).relu().Test();
  NeonConvTester().stride(1).in_c(50).out_c(13).h(4).w(131).Test();
  NeonConvTester().stride(1).in_c(100).out_c(9).h(3).w(60).Test();
  NeonConvTester().stride(1).in_c(130).out_c(11).h(2).w(120).relu().Test();
  NeonConvTester().stride(1).in_c(23).out_c(8).h(2).w(250).clamp(-0.5f, 0.75f).Test();
}
TEST(F32Conv3x3s2p1Neon8x12, SegmentsAndChunks) {
  NeonConvTester().stride(2).in_c(2).out_c(5).h(3).w(481).relu().Test();
  NeonConvTester().stride(2).in_c(50).out_c(13).h(5).w(263).Test();
  NeonConvTester().stride(2).in_c(64).out_c(9).h(4).w(120).Test();
  NeonConvTester().stride(2).in_c(23).out_c(8).h(3).w(130).clamp(-0.5f, 0.75f).Test();
}

TEST(F32Conv3x3Neon8x12, FusedClamp) {
  for (int stride : {1, 2}) {
    for (int w : {2, 13, 16}) {
      NeonConvTester().stride(stride).in_c(5).out_c(11).h(7).w(w).relu().Test();
      NeonConvTester().stride(stride).in_c(5).out_c(11).h(7).w(w).clamp(-0.5f, 0.75f).Test();
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(F32Conv1x1Neon8x12, AllTileTails) {
  // pixels % 12 = 0..11, below and above one chunk of 96.
  for (int pixels : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 16, 17, 22, 23, 95, 96, 97, 100, 165, 203}) {
    for (const auto& c : {std::pair{1, 1}, std::pair{1, 24}, std::pair{2, 7}, std::pair{3, 9}, std::pair{64, 1},
                          std::pair{64, 65}, std::pair{65, 16}, std::pair{128, 64}, std::pair{5, 3}}) {
      NeonConvTester().kernel_size(1).in_c(c.first).out_c(c.second).h(1).w(pixels).Test();
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(F32Conv1x1Neon8x12, FusedClamp) {
  NeonConvTester().kernel_size(1).in_c(9).out_c(13).h(3).w(29).relu().Test();
  NeonConvTester().kernel_size(1).in_c(9).out_c(13).h(3).w(29).clamp(-0.5f, 0.75f).Test();
}

// Every convolution of one 480x352 XFeat forward pass (the 360-row frame resized to a multiple of
// 32), unclamped so negative sums are compared too. Sizes follow the strides in backbone_layers()
// order (skip1.1 comes after block1 and runs at its output size, the 4x4-pooled input), except
// that block_fusion and the heads run at block3's output size, as in xfeat_layers_test.cc.
TEST(XFeatConvShapesNeon, MatchGeneric) {
  int h = 352, w = 480, eighth_h = 0, eighth_w = 0;
  for (const codegen::LayerSpec& spec : codegen::backbone_layers()) {
    if (spec.name == "block_fusion.0") h = eighth_h, w = eighth_w;
    NeonConvTester()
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

}  // namespace
}  // namespace xfeat::kernels
