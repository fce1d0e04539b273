// f32_l2norm_channels__generic: PyTorch's F.normalize(dim=1) numbers (with an all-zero pixel,
// where the 1e-12 clamp applies), then the naive reference around the 64-pixel chunk and in place.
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

TEST(F32L2NormChannelsGeneric, MatchesTorch) {
  constexpr int kChannels = 3, kPixels = 6;
  std::vector<float> in = pattern(kChannels * kPixels, 2.0f);
  for (int ch = 0; ch < kChannels; ++ch) in[ch * kPixels + 5] = 0.0f;
  std::vector<float> out(in.size());
  f32_l2norm_channels__generic(kChannels, kPixels, in.data(), out.data(), 0, kPixels);
  for (size_t i = 0; i < out.size(); ++i) ASSERT_NEAR(out[i], torch_expected::kL2Norm3x6[i], 2e-7f) << "at " << i;
}

TEST(F32L2NormChannelsGeneric, MatchesReference) {
  std::mt19937 rng(kSeed);
  for (int c : {1, 3, 64}) {
    for (int pixels : {1, 7, 63, 64, 65, 130, 2640}) {
      GuardedBuffer in(static_cast<size_t>(c) * pixels);
      fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
      GuardedBuffer out(in.size(), kOutputGuard);
      // In two pixel ranges (the graph's split), the first possibly empty.
      f32_l2norm_channels__generic(c, pixels, in.data(), out.data(), 0, pixels / 3);
      f32_l2norm_channels__generic(c, pixels, in.data(), out.data(), pixels / 3, pixels);
      ASSERT_TRUE(out.guards_intact()) << "c=" << c << " pixels=" << pixels;
      std::vector<double> ref;
      reference::l2norm_channels(c, pixels, in.data(), ref);
      for (size_t i = 0; i < ref.size(); ++i) {
        ASSERT_NEAR(out[i], ref[i], 1e-6) << "c=" << c << " pixels=" << pixels << " at " << i;
      }
    }
  }
}

TEST(F32L2NormChannelsGeneric, InPlace) {
  std::vector<float> data = pattern(5 * 100);
  std::vector<float> separate(data.size());
  f32_l2norm_channels__generic(5, 100, data.data(), separate.data(), 0, 100);
  f32_l2norm_channels__generic(5, 100, data.data(), data.data(), 0, 100);
  EXPECT_EQ(data, separate);
}

}  // namespace
}  // namespace xfeat::kernels
