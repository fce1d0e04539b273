// This target's SIMD instance norm and its passes against the generic ones: f32_instance_norm__neon_x16
// on aarch64, f32_instance_norm__avx512f_x32 on x86-64 (skipped without AVX-512F), to the tolerance
// of kernels_neon.h / kernels_avx512.h: block sums within 1e-12 of their terms' magnitude, the
// apply pass bit for bit, outputs within 1 ulp; and the whole-plane call with the same bits as the
// passes split over blocks and pixel ranges (the graph's split at any thread count).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/simd_op_kernels.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

constexpr const char* kSimd = SimdOpKernels::kIsa;
constexpr auto kSimdPartials = SimdOpKernels::instance_norm_partials;
constexpr auto kSimdApply = SimdOpKernels::instance_norm_apply;
constexpr auto kSimdNorm = SimdOpKernels::instance_norm;

constexpr float kEps = 1e-5f;

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

float ulp(float v) {
  const float a = std::fabs(v);
  return std::nextafter(a, std::numeric_limits<float>::infinity()) - a;
}

// Plane sizes: tails of the 16-pixel (NEON) and 32-pixel (AVX-512) loops, block boundaries, XFeat's frame plane.
const int kPixelCounts[] = {1, 7, 15, 16, 17, 31, 32, 33, 47, 1023, 1024, 1025, 3 * 1024 + 5, 352 * 480};

TEST(F32InstanceNormSimd, PartialsWithinTolerance) {
  if (!SimdOpKernels::available()) GTEST_SKIP() << "no AVX-512F";
  std::mt19937 rng(kSeed);
  for (int pixels : kPixelCounts) {
    GuardedBuffer in(pixels);
    fill_uniform(in.data(), pixels, 0.25f, 1.0f, rng);  // an offset mean, as an image plane has
    const int blocks = instance_norm_blocks(pixels);
    std::vector<double> expected(blocks), got(blocks);
    const double mean = 0.6;
    for (const double* m : {static_cast<const double*>(nullptr), &mean}) {
      f32_instance_norm_partials__generic(pixels, in.data(), m, 0, blocks, expected.data());
      kSimdPartials(pixels, in.data(), m, 0, blocks, got.data());
      for (int b = 0; b < blocks; ++b) {
        double magnitude = 0.0;
        for (int p = b * kInstanceNormBlock; p < std::min(pixels, (b + 1) * kInstanceNormBlock); ++p)
          magnitude += m ? (in[p] - *m) * (in[p] - *m) : std::fabs(in[p]);
        ASSERT_LE(std::fabs(got[b] - expected[b]), 1e-12 * magnitude)
            << "pixels=" << pixels << " block " << b << (m ? " squares" : " sums") << ": " << kSimd << " " << got[b]
            << " generic " << expected[b];
      }
    }
  }
}

TEST(F32InstanceNormSimd, ApplyBitExactOnRanges) {
  if (!SimdOpKernels::available()) GTEST_SKIP() << "no AVX-512F";
  std::mt19937 rng(kSeed);
  constexpr int kPixels = 1000;
  GuardedBuffer in(kPixels);
  fill_uniform(in.data(), kPixels, -3.0f, 5.0f, rng);
  for (int begin : {0, 1, 5, 16}) {
    for (int end : {begin, begin + 1, begin + 15, begin + 16, begin + 17, begin + 33, 999, kPixels}) {
      GuardedBuffer expected(kPixels, kOutputGuard), got(kPixels, kOutputGuard);
      f32_instance_norm_apply__generic(in.data(), 0.7, 1.9, expected.data(), begin, end);
      kSimdApply(in.data(), 0.7, 1.9, got.data(), begin, end);
      ASSERT_TRUE(got.guards_intact()) << begin << ".." << end;
      for (int p = 0; p < kPixels; ++p)
        ASSERT_TRUE(same_bits(got[p], expected[p])) << begin << ".." << end << " at " << p;
    }
  }
}

TEST(F32InstanceNormSimd, WithinOneUlpOfGeneric) {
  if (!SimdOpKernels::available()) GTEST_SKIP() << "no AVX-512F";
  std::mt19937 rng(kSeed);
  for (int c : {1, 3}) {
    for (int pixels : kPixelCounts) {
      const size_t n = static_cast<size_t>(c) * pixels;
      GuardedBuffer in(n);
      fill_uniform(in.data(), n, 0.25f, 1.0f, rng);
      GuardedBuffer expected(n, kOutputGuard), got(n, kOutputGuard);
      f32_instance_norm__generic(c, pixels, in.data(), expected.data(), kEps);
      kSimdNorm(c, pixels, in.data(), got.data(), kEps);
      ASSERT_TRUE(got.guards_intact()) << "c=" << c << " pixels=" << pixels;
      for (size_t i = 0; i < n; ++i)
        ASSERT_LE(std::fabs(got[i] - expected[i]), ulp(expected[i]))
            << "c=" << c << " pixels=" << pixels << " at " << i << ": " << kSimd << " " << got[i] << " generic " << expected[i];
    }
  }
}

// The graph's split plane (cpp_emitter.cc's emit_instance_norm_passes) over `parts` ranges.
void split_passes(int pixels, const float* in, float* out, int parts) {
  const int blocks = instance_norm_blocks(pixels);
  std::vector<double> partials(blocks);
  auto sums = [&](const double* mean) {
    for (int part = 0; part < parts; ++part)
      kSimdPartials(pixels, in, mean, blocks * part / parts, blocks * (part + 1) / parts,
                                          partials.data() + blocks * part / parts);
    return instance_norm_total(blocks, partials.data());
  };
  const double mean = sums(nullptr) / pixels;
  const double inv_std = instance_norm_inv_std(sums(&mean), pixels, kEps);
  for (int part = 0; part < parts; ++part)
    kSimdApply(in, mean, inv_std, out, pixels * part / parts, pixels * (part + 1) / parts);
}

TEST(F32InstanceNormSimd, SplitPassesSameBitsAsOneCall) {
  if (!SimdOpKernels::available()) GTEST_SKIP() << "no AVX-512F";
  std::mt19937 rng(kSeed);
  for (int pixels : {1025, 3 * 1024 + 5, 352 * 480}) {
    GuardedBuffer in(pixels);
    fill_uniform(in.data(), pixels, 0.25f, 1.0f, rng);
    GuardedBuffer whole(pixels, kOutputGuard);
    kSimdNorm(1, pixels, in.data(), whole.data(), kEps);
    for (int parts : {1, 2, 3, 4}) {
      GuardedBuffer split(pixels, kOutputGuard);
      split_passes(pixels, in.data(), split.data(), parts);
      for (int p = 0; p < pixels; ++p)
        ASSERT_TRUE(same_bits(split[p], whole[p])) << "pixels=" << pixels << " parts=" << parts << " at " << p;
    }
  }
}

TEST(F32InstanceNormSimd, InPlace) {
  if (!SimdOpKernels::available()) GTEST_SKIP() << "no AVX-512F";
  std::mt19937 rng(kSeed);
  GuardedBuffer data(2 * 1031);
  fill_uniform(data.data(), data.size(), -1.0f, 2.0f, rng);
  GuardedBuffer separate(data.size(), kOutputGuard);
  kSimdNorm(2, 1031, data.data(), separate.data(), kEps);
  kSimdNorm(2, 1031, data.data(), data.data(), kEps);
  for (size_t i = 0; i < data.size(); ++i) ASSERT_TRUE(same_bits(data[i], separate[i])) << "at " << i;
}

}  // namespace
}  // namespace xfeat::kernels
