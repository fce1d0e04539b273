// f32_l2norm_channels__neon_x16 against the generic kernel (aarch64 only): bit for bit
// (kernels_neon.h), on pixel ranges with every tail of the 16-pixel step, in place, with zero
// vectors (the 1e-12 floor) and on XFeat's 64-channel descriptor map.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <utility>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/kernel_test_data.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

void compare(int c, int pixels, int begin, int end, std::mt19937& rng) {
  const size_t n = static_cast<size_t>(c) * pixels;
  GuardedBuffer in(n);
  fill_uniform(in.data(), n, -1.0f, 1.0f, rng);
  if (pixels > 3)
    for (int ch = 0; ch < c; ++ch) in[static_cast<size_t>(ch) * pixels + 3] = 0.0f;  // a zero vector
  GuardedBuffer expected(n, kOutputGuard), got(n, kOutputGuard);
  f32_l2norm_channels__generic(c, pixels, in.data(), expected.data(), begin, end);
  f32_l2norm_channels__neon_x16(c, pixels, in.data(), got.data(), begin, end);
  ASSERT_TRUE(got.guards_intact()) << "c=" << c << " pixels=" << pixels;
  for (size_t i = 0; i < n; ++i)
    ASSERT_TRUE(same_bits(got[i], expected[i]))
        << "c=" << c << " pixels=" << pixels << " range " << begin << ".." << end << " at " << i << ": neon "
        << got[i] << " generic " << expected[i];
  // In place.
  f32_l2norm_channels__neon_x16(c, pixels, in.data(), in.data(), begin, end);
  for (size_t i = 0; i < n; ++i)
    ASSERT_TRUE(same_bits(in[i], expected[i]) || expected[i] == kOutputGuard) << "in place, at " << i;
}

TEST(F32L2NormChannelsNeon, BitExactOnRanges) {
  std::mt19937 rng(kSeed);
  for (int c : {1, 3, 64}) {
    for (int pixels : {1, 5, 15, 16, 17, 33, 100}) {
      const std::pair<int, int> ranges[] = {{0, pixels}, {0, pixels / 2}, {pixels / 3, pixels}};
      for (auto [begin, end] : ranges) {
        compare(c, pixels, begin, end, rng);
        if (HasFatalFailure()) return;
      }
    }
  }
  compare(64, 60 * 44, 0, 60 * 44, rng);  // XFeat's descriptor map of a 480x352 frame
}

}  // namespace
}  // namespace xfeat::kernels
