// f32_avgpool4x4s4__generic: bit-exact against PyTorch's avg_pool2d(4, 4) (same summation order),
// then the naive reference on sizes that are and are not multiples of 4 and the XFeat frame.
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

TEST(F32AvgPool4x4s4Generic, MatchesTorchExactly) {
  const std::vector<float> in = pattern(2 * 8 * 12);
  GuardedBuffer out(2 * 2 * 3, kOutputGuard);
  f32_avgpool4x4s4__generic(2, 8, 12, in.data(), out.data());
  ASSERT_TRUE(out.guards_intact());
  for (size_t i = 0; i < out.size(); ++i) ASSERT_EQ(out[i], torch_expected::kAvgPool2x8x12[i]) << "at " << i;
}

TEST(F32AvgPool4x4s4Generic, MatchesReference) {
  std::mt19937 rng(kSeed);
  for (int c : {1, 3}) {
    for (int h : {4, 7, 8, 13, 352}) {
      for (int w : {4, 5, 12, 27, 480}) {
        GuardedBuffer in(static_cast<size_t>(c) * h * w);
        fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
        GuardedBuffer out(static_cast<size_t>(c) * (h / 4) * (w / 4), kOutputGuard);
        f32_avgpool4x4s4__generic(c, h, w, in.data(), out.data());
        ASSERT_TRUE(out.guards_intact()) << "c=" << c << " h=" << h << " w=" << w;
        std::vector<double> ref;
        reference::avgpool(c, h, w, 4, in.data(), ref);
        for (size_t i = 0; i < ref.size(); ++i) {
          ASSERT_NEAR(out[i], ref[i], 1e-6) << "c=" << c << " h=" << h << " w=" << w << " at " << i;
        }
      }
    }
  }
}

}  // namespace
}  // namespace xfeat::kernels
