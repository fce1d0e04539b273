// f32_instance_norm__generic: PyTorch's F.instance_norm numbers (including a constant channel,
// where eps decides), then the naive double reference on odd sizes and the frame plane.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/naive_reference.h"
#include "tests/kernels/torch_expected.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

constexpr float kEps = 1e-5f;  // F.instance_norm's default, as the reference uses it

TEST(F32InstanceNormGeneric, MatchesTorch) {
  constexpr int kChannels = 3, kPixels = 5 * 7;
  std::vector<float> in = pattern(kChannels * kPixels, 3.0f);
  for (int p = 0; p < kPixels; ++p) in[2 * kPixels + p] = 0.25f;
  std::vector<float> out(in.size());
  f32_instance_norm__generic(kChannels, kPixels, in.data(), out.data(), kEps);
  // torch's float statistics and ours in double differ by ~1 ulp of values up to ~2.
  for (size_t i = 0; i < out.size(); ++i) {
    ASSERT_NEAR(out[i], torch_expected::kInstanceNorm3x5x7[i], 1e-6f) << "at " << i;
  }
}

TEST(F32InstanceNormGeneric, MatchesReference) {
  std::mt19937 rng(kSeed);
  for (int c : {1, 3, 4}) {
    for (int pixels : {1, 2, 3, 7, 13, 24 * 13, 352 * 480}) {
      GuardedBuffer in(static_cast<size_t>(c) * pixels);
      // An offset mean, as an image plane has: a naive float sum would lose digits here.
      fill_uniform(in.data(), in.size(), 0.25f, 1.0f, rng);
      GuardedBuffer out(in.size(), kOutputGuard);
      f32_instance_norm__generic(c, pixels, in.data(), out.data(), kEps);
      ASSERT_TRUE(out.guards_intact()) << "c=" << c << " pixels=" << pixels;
      std::vector<double> ref;
      reference::instance_norm(c, pixels, in.data(), kEps, ref);
      for (size_t i = 0; i < ref.size(); ++i) {
        ASSERT_NEAR(out[i], ref[i], 1e-6 * (1.0 + std::abs(ref[i])))
            << "c=" << c << " pixels=" << pixels << " at " << i;
      }
    }
  }
}

TEST(F32InstanceNormGeneric, InPlace) {
  std::vector<float> data = pattern(2 * 50, 2.0f);
  std::vector<float> separate(data.size());
  f32_instance_norm__generic(2, 50, data.data(), separate.data(), kEps);
  f32_instance_norm__generic(2, 50, data.data(), data.data(), kEps);
  EXPECT_EQ(data, separate);
}

// The passes the graph shares among threads (kernels.h), on uneven block and pixel ranges: the
// same bits as one call.
TEST(F32InstanceNormGeneric, PassesOnRangesMatchOneCall) {
  const int pixels = 5 * kInstanceNormBlock + 77;
  const std::vector<float> in = pattern(pixels, 3.0f);
  std::vector<float> whole(in.size()), split(in.size());
  f32_instance_norm__generic(1, pixels, in.data(), whole.data(), kEps);
  const int blocks = instance_norm_blocks(pixels);
  std::vector<double> partials(blocks);
  auto sums = [&](const double* mean) {
    const int bounds[] = {0, 1, 4, blocks};  // ranges [0, 1), [1, 4), [4, blocks)
    for (int i = 0; i < 3; ++i)
      f32_instance_norm_partials__generic(pixels, in.data(), mean, bounds[i], bounds[i + 1],
                                          partials.data() + bounds[i]);
    return instance_norm_total(blocks, partials.data());
  };
  const double mean = sums(nullptr) / pixels;
  const double inv_std = instance_norm_inv_std(sums(&mean), pixels, kEps);
  f32_instance_norm_apply__generic(in.data(), mean, inv_std, split.data(), 0, 1000);
  f32_instance_norm_apply__generic(in.data(), mean, inv_std, split.data(), 1000, pixels);
  EXPECT_EQ(0, std::memcmp(whole.data(), split.data(), whole.size() * sizeof(float)));
}

}  // namespace
}  // namespace xfeat::kernels
