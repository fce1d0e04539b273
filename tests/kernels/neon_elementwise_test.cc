// f32_add__neon_x16 against the generic kernel (aarch64 only): bit for bit (kernels_neon.h), on
// every tail of its loops and in place. (space_to_depth8: space_to_depth8_simd_test.cc.)
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/kernel_test_data.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

TEST(F32AddNeon, BitExactOnEveryTail) {
  std::mt19937 rng(kSeed);
  for (size_t n : {0, 1, 3, 4, 5, 15, 16, 17, 20, 33, 64 * 60 * 80 + 7}) {
    GuardedBuffer a(n), b(n);
    fill_uniform(a.data(), n, -2.0f, 2.0f, rng);
    fill_uniform(b.data(), n, -2.0f, 2.0f, rng);
    GuardedBuffer expected(n, kOutputGuard), got(n, kOutputGuard);
    f32_add__generic(n, a.data(), b.data(), expected.data());
    f32_add__neon_x16(n, a.data(), b.data(), got.data());
    ASSERT_TRUE(got.guards_intact()) << "n=" << n;
    for (size_t i = 0; i < n; ++i) ASSERT_TRUE(same_bits(got[i], expected[i])) << "n=" << n << " at " << i;
    // In place, as the skip connections add.
    f32_add__neon_x16(n, a.data(), b.data(), a.data());
    for (size_t i = 0; i < n; ++i) ASSERT_TRUE(same_bits(a[i], expected[i])) << "in place, n=" << n << " at " << i;
  }
}

}  // namespace
}  // namespace xfeat::kernels
