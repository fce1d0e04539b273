// f32_conv3x3s{1,2}p1__generic against the naive reference on odd and even sizes, every
// output-channel tail of the 4-channel block, and each clamp mode.
#include <gtest/gtest.h>

#include <cmath>

#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/conv_tester.h"

namespace xfeat::kernels {
namespace {

using testing::ConvTester;

constexpr int kSizes[] = {1, 2, 3, 7, 8, 13, 24};
// (in_c, out_c): out_c % 4 = 0, 1, 2, 3 all appear, so the block tail runs.
constexpr int kChannels[][2] = {{1, 1}, {1, 4}, {3, 5}, {4, 8}, {8, 3}, {13, 13}, {24, 24}, {3, 6}};

void sweep_sizes_and_channels(int stride, testing::Conv3x3Fn conv) {
  for (int h : kSizes) {
    for (int w : kSizes) {
      for (const auto& c : kChannels) {
        ConvTester().kernel_size(3).stride(stride).in_c(c[0]).out_c(c[1]).h(h).w(w).Test(conv);
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
  }
}

void sweep_clamps(int stride, testing::Conv3x3Fn conv) {
  for (int h : {1, 7, 8}) {
    for (int w : {2, 13}) {
      ConvTester().kernel_size(3).stride(stride).in_c(5).out_c(7).h(h).w(w).relu().Test(conv);
      ConvTester().kernel_size(3).stride(stride).in_c(5).out_c(7).h(h).w(w).clamp(-0.5f, 0.75f).Test(conv);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(F32Conv3x3s1p1Generic, OddAndEvenSizesAllChannelTails) { sweep_sizes_and_channels(1, f32_conv3x3s1p1__generic); }
TEST(F32Conv3x3s1p1Generic, FusedClamp) { sweep_clamps(1, f32_conv3x3s1p1__generic); }
TEST(F32Conv3x3s1p1Generic, WideRows) {
  ConvTester().kernel_size(3).stride(1).in_c(2).out_c(5).h(5).w(481).relu().Test(f32_conv3x3s1p1__generic);
}

TEST(F32Conv3x3s2p1Generic, OddAndEvenSizesAllChannelTails) { sweep_sizes_and_channels(2, f32_conv3x3s2p1__generic); }
TEST(F32Conv3x3s2p1Generic, FusedClamp) { sweep_clamps(2, f32_conv3x3s2p1__generic); }
TEST(F32Conv3x3s2p1Generic, WideRows) {
  ConvTester().kernel_size(3).stride(2).in_c(2).out_c(5).h(5).w(481).relu().Test(f32_conv3x3s2p1__generic);
}

// Row ranges (the graph's row splits): halo rows read from the neighbours, padding only at the
// image border, the same bits as one call.
TEST(F32Conv3x3Generic, RowRangesMatchOneCall) {
  for (int ranges : {2, 3, 5}) {
    ConvTester t;
    t.kernel_size(3).in_c(3).out_c(6).h(11).w(13).relu().ranges(ranges);
    t.stride(1).Test(f32_conv3x3s1p1__generic);
    t.stride(2).Test(f32_conv3x3s2p1__generic);
    if (HasFatalFailure()) return;
  }
}

}  // namespace
}  // namespace xfeat::kernels
