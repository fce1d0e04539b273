// f32_add__neon_x16 and f32_space_to_depth8__neon_x4 against the generic kernels (aarch64 only):
// bit for bit (kernels_neon.h), on every tail of their loops, in place, and on row ranges.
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

TEST(F32SpaceToDepth8Neon, BitExactOnShapesAndRowRanges) {
  std::mt19937 rng(kSeed);
  // Cell columns: under one 4-cell step, tails 1 to 3, XFeat's 480x352 frame (44 cells).
  const std::pair<int, int> shapes[] = {{8, 8}, {16, 24}, {8, 32}, {24, 40}, {16, 56}, {480, 352}};
  for (auto [h, w] : shapes) {
    const int cells_h = h / 8, cells_w = w / 8;
    GuardedBuffer in(static_cast<size_t>(h) * w);
    fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
    const std::pair<int, int> row_ranges[] = {{0, cells_h}, {0, cells_h / 2}, {cells_h / 2, cells_h}};
    for (auto [begin, end] : row_ranges) {
      const size_t n = static_cast<size_t>(64) * cells_h * cells_w;
      GuardedBuffer expected(n, kOutputGuard), got(n, kOutputGuard);
      f32_space_to_depth8__generic(h, w, in.data(), expected.data(), begin, end);
      f32_space_to_depth8__neon_x4(h, w, in.data(), got.data(), begin, end);
      ASSERT_TRUE(got.guards_intact()) << h << "x" << w;
      for (size_t i = 0; i < n; ++i)
        ASSERT_TRUE(same_bits(got[i], expected[i])) << h << "x" << w << " rows " << begin << ".." << end << " at " << i;
    }
  }
}

}  // namespace
}  // namespace xfeat::kernels
