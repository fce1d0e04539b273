// The elementwise kernels: f32_add (also in place), f32_sigmoid (PyTorch's numbers, saturation)
// and u8_to_f32 (every byte bit-exact against the reference's `.float() / 255.0`).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/torch_expected.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

TEST(F32AddGeneric, SumsAndAliases) {
  std::mt19937 rng(kSeed);
  for (size_t n : {size_t{1}, size_t{3}, size_t{17}, size_t{24 * 88 * 120}}) {
    std::vector<float> a(n), b(n);
    fill_uniform(a.data(), n, -1.0f, 1.0f, rng);
    fill_uniform(b.data(), n, -1.0f, 1.0f, rng);
    GuardedBuffer out(n, kOutputGuard);
    f32_add__generic(n, a.data(), b.data(), out.data());
    ASSERT_TRUE(out.guards_intact()) << "n=" << n;
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(out[i], a[i] + b[i]) << "n=" << n << " at " << i;
    std::vector<float> in_place = a;
    f32_add__generic(n, in_place.data(), b.data(), in_place.data());  // out aliases a
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(in_place[i], out[i]) << "n=" << n << " at " << i;
    in_place = b;
    f32_add__generic(n, a.data(), in_place.data(), in_place.data());  // out aliases b
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(in_place[i], out[i]) << "n=" << n << " at " << i;
  }
}

TEST(F32SigmoidGeneric, MatchesTorch) {
  const std::vector<float> in = pattern(40, 12.0f);
  std::vector<float> out(in.size());
  f32_sigmoid__generic(in.size(), in.data(), out.data());
  for (size_t i = 0; i < in.size(); ++i) {
    ASSERT_NEAR(out[i], torch_expected::kSigmoid40[i], 2e-7f) << "sigmoid(" << in[i] << ")";
  }
}

TEST(F32SigmoidGeneric, SaturatesAndAliases) {
  std::vector<float> v = {-1000.0f, -88.0f, 0.0f, 88.0f, 1000.0f, -INFINITY, INFINITY};
  f32_sigmoid__generic(v.size(), v.data(), v.data());
  EXPECT_EQ(v[0], 0.0f);
  EXPECT_NEAR(v[1], 0.0f, 1e-37f);
  EXPECT_EQ(v[2], 0.5f);
  EXPECT_EQ(v[3], 1.0f);
  EXPECT_EQ(v[4], 1.0f);
  EXPECT_EQ(v[5], 0.0f);
  EXPECT_EQ(v[6], 1.0f);
}

TEST(U8ToF32Generic, EveryByteMatchesTorchDivision) {
  // One row of all 256 values, then the same bytes as 16 rows of 16 with a padded stride.
  uint8_t bytes[256];
  for (int i = 0; i < 256; ++i) bytes[i] = static_cast<uint8_t>(i);
  GuardedBuffer out(256, kOutputGuard);
  u8_to_f32__generic(1, 256, bytes, 256, 255.0f, out.data());
  ASSERT_TRUE(out.guards_intact());
  for (int i = 0; i < 256; ++i) ASSERT_EQ(out[i], torch_expected::kByteOver255[i]) << "byte " << i;

  constexpr int kStride = 20;
  uint8_t padded[16 * kStride] = {};
  for (int i = 0; i < 256; ++i) padded[(i / 16) * kStride + i % 16] = static_cast<uint8_t>(i);
  GuardedBuffer strided(256, kOutputGuard);
  u8_to_f32__generic(16, 16, padded, kStride, 255.0f, strided.data());
  ASSERT_TRUE(strided.guards_intact());
  for (int i = 0; i < 256; ++i) ASSERT_EQ(strided[i], torch_expected::kByteOver255[i]) << "byte " << i;
}

}  // namespace
}  // namespace xfeat::kernels
