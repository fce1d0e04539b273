// f32_conv1x1__generic against the naive reference: pixel counts around the vector width, every
// output-channel tail of the 4-channel block, and each clamp mode.
#include <gtest/gtest.h>

#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/conv_tester.h"

namespace xfeat::kernels {
namespace {

using testing::ConvTester;

constexpr int kChannels[][2] = {{1, 1}, {1, 24}, {3, 5}, {4, 8}, {8, 3}, {13, 13}, {24, 24}, {64, 65}};

TEST(F32Conv1x1Generic, PixelCountsAndChannelTails) {
  for (int pixels : {1, 2, 3, 7, 8, 13, 24, 100}) {
    for (const auto& c : kChannels) {
      ConvTester().kernel_size(1).stride(1).in_c(c[0]).out_c(c[1]).h(1).w(pixels).Test(f32_conv1x1__generic);
      if (HasFatalFailure()) return;
    }
  }
}

TEST(F32Conv1x1Generic, FusedClamp) {
  for (int pixels : {5, 64}) {
    ConvTester().kernel_size(1).in_c(9).out_c(6).h(1).w(pixels).relu().Test(f32_conv1x1__generic);
    ConvTester().kernel_size(1).in_c(9).out_c(6).h(1).w(pixels).clamp(-0.25f, 0.5f).Test(f32_conv1x1__generic);
  }
}

TEST(F32Conv1x1Generic, PixelRangesMatchOneCall) {
  for (int ranges : {2, 3, 5}) {
    ConvTester().kernel_size(1).in_c(9).out_c(13).h(7).w(11).relu().ranges(ranges).Test(f32_conv1x1__generic);
    if (HasFatalFailure()) return;
  }
}

}  // namespace
}  // namespace xfeat::kernels
