// f32_space_to_depth8__generic: the slot -> pixel map PyTorch's unfold/reshape/permute produces,
// then the naive reference on other multiples of 8 including the XFeat frame.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/naive_reference.h"
#include "tests/kernels/torch_expected.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

TEST(F32SpaceToDepth8Generic, MatchesTorchUnfold) {
  // Input value = flat pixel index, so each output value names the pixel it came from.
  constexpr int kH = 16, kW = 24;
  std::vector<float> in(kH * kW);
  for (size_t i = 0; i < in.size(); ++i) in[i] = static_cast<float>(i);
  GuardedBuffer out(in.size(), kOutputGuard);
  f32_space_to_depth8__generic(kH, kW, in.data(), out.data(), 0, kH / 8);
  ASSERT_TRUE(out.guards_intact());
  for (size_t i = 0; i < out.size(); ++i) ASSERT_EQ(out[i], torch_expected::kSpaceToDepth16x24[i]) << "slot " << i;
}

TEST(F32SpaceToDepth8Generic, MatchesReference) {
  std::mt19937 rng(kSeed);
  for (int h : {8, 16, 56, 352}) {
    for (int w : {8, 24, 40, 480}) {
      GuardedBuffer in(static_cast<size_t>(h) * w);
      fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
      GuardedBuffer out(in.size(), kOutputGuard);
      // In two row ranges (the graph's row split), the first possibly empty.
      f32_space_to_depth8__generic(h, w, in.data(), out.data(), 0, h / 16);
      f32_space_to_depth8__generic(h, w, in.data(), out.data(), h / 16, h / 8);
      ASSERT_TRUE(out.guards_intact()) << "h=" << h << " w=" << w;
      std::vector<float> ref;
      reference::space_to_depth8(h, w, in.data(), ref);
      for (size_t i = 0; i < ref.size(); ++i) ASSERT_EQ(out[i], ref[i]) << "h=" << h << " w=" << w << " slot " << i;
    }
  }
}

}  // namespace
}  // namespace xfeat::kernels
