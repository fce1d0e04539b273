// The Winograd F(4x4, 3x3) convolutions (runtime/kernels/winograd_f4x4_3x3.h) against the exact
// (double) direct convolution, within the stated bound
//   |wino - exact| <= kWinogradErrorFactor * FLT_EPSILON * sqrt(9 in_c + 1) * (|bias| + sum |w| * max|x|),
// max|x| over the output's 6x6 input tile: the generic kernel (the specification) on every target,
// on aarch64 the NEON kernel too, on x86-64 with AVX-512F the AVX-512 kernel, which is also within
// its stated tolerance of the generic kernel (kernels_avx512.h). Every tile tail (h, w mod 4), partial output-channel blocks,
// tile blocks past 12 and the tile rows that split them, clamps, XFeat's Winograd layers at their
// real shapes, and bit-identical results for any split into output-channel or tile ranges (the
// threads').
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "runtime/kernels/generic/kernels.h"
#include "runtime/kernels/weight_layout.h"
#include "runtime/kernels/winograd_f4x4_3x3.h"
#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/naive_reference.h"
#if defined(__aarch64__)
#include "runtime/kernels/arm/kernels_neon.h"
#elif defined(__x86_64__)
#include "runtime/kernels/isa_support.h"
#include "runtime/kernels/x86/kernels_avx512.h"
#endif

namespace xfeat::kernels {
namespace {

using testing::GuardedBuffer;
using WinoFn = void (*)(int, int, int, const float*, int, const float*, const float*, float*, float, float, int, int,
                        float*);

struct WinoKernel {
  const char* name;
  WinoFn fn;
  size_t (*scratch_floats)(int in_c);
  // > 0: also checked against the generic kernel, |err| <= generic_factor * FLT_EPSILON * sqrt(K) * magnitude.
  float generic_factor = 0.0f;
};

std::vector<WinoKernel> wino_kernels() {
  std::vector<WinoKernel> k = {
      {"f32_conv3x3s1p1_wino4x4__generic", f32_conv3x3s1p1_wino4x4__generic, winograd::scratch_floats}};
#if defined(__aarch64__)
  k.push_back({"f32_conv3x3s1p1_wino4x4__neon_8x12", f32_conv3x3s1p1_wino4x4__neon_8x12, winograd::scratch_floats});
#elif defined(__x86_64__)
  if (cpu_runs_isa("avx512"))
    k.push_back({"f32_conv3x3s1p1_wino4x4__avx512f_16x16", f32_conv3x3s1p1_wino4x4__avx512f_16x16,
                 wino4x4_avx512_scratch_floats, winograd::kWinogradErrorFactor});
#endif
  return k;
}

struct Case {
  int in_c, out_c, h, w;
  float out_min = -INFINITY, out_max = INFINITY;
  uint32_t seed = testing::kSeed;
  std::string text() const {
    char s[160];
    std::snprintf(s, sizeof s, "in_c=%d out_c=%d h=%d w=%d clamp=[%g, %g] seed=%u", in_c, out_c, h, w, out_min,
                  out_max, seed);
    return s;
  }
};

struct Data {
  std::vector<float> in, weights, bias, packed, packed_bias;
};

Data make_data(const Case& c) {
  std::mt19937 rng(c.seed);
  Data d;
  d.in.resize(static_cast<size_t>(c.in_c) * c.h * c.w);
  d.weights.resize(static_cast<size_t>(c.out_c) * c.in_c * 9);
  d.bias.resize(c.out_c);
  testing::fill_uniform(d.in.data(), d.in.size(), -1.0f, 1.0f, rng);
  testing::fill_uniform(d.weights.data(), d.weights.size(), -1.0f, 1.0f, rng);
  testing::fill_uniform(d.bias.data(), d.bias.size(), -1.0f, 1.0f, rng);
  // Zero regions, as after a ReLU: the bound must hold where the 3x3 window is zero but its tile is not.
  for (size_t i = 0; i < d.in.size(); i += 7) d.in[i] = std::max(d.in[i], 0.0f);
  constexpr WeightLayout kLayout = WeightLayout::kWinograd4x4Blocked8;
  d.packed.resize(packed_weight_floats(kLayout, c.out_c, c.in_c, 9));
  d.packed_bias.resize(packed_bias_floats(kLayout, c.out_c));
  pack_conv_weights(kLayout, c.out_c, c.in_c, 9, d.weights.data(), d.bias.data(), d.packed.data(),
                    d.packed_bias.data());
  return d;
}

// bound_magnitude(oc, y, x) = |bias| + sum over ic and taps of |w| * max |x| over the 6x6 tile of
// output (y, x) (tiles from the top left), from per-channel tile maxima and weight sums.
class TileMagnitude {
 public:
  TileMagnitude(const Case& c, const Data& d) : c_(c), d_(d), tiles_x_((c.w + 3) / 4), tiles_((c.h + 3) / 4 * tiles_x_) {
    tile_max_.assign(static_cast<size_t>(c.in_c) * tiles_, 0.0);
    for (int ic = 0; ic < c.in_c; ++ic)
      for (int t = 0; t < tiles_; ++t) {
        const int y0 = t / tiles_x_ * 4 - 1, x0 = t % tiles_x_ * 4 - 1;
        double m = 0.0;
        for (int r = std::max(y0, 0); r < std::min(y0 + 6, c.h); ++r)
          for (int q = std::max(x0, 0); q < std::min(x0 + 6, c.w); ++q)
            m = std::max(m, std::abs(static_cast<double>(d.in[(static_cast<size_t>(ic) * c.h + r) * c.w + q])));
        tile_max_[static_cast<size_t>(ic) * tiles_ + t] = m;
      }
    weight_sum_.assign(static_cast<size_t>(c.out_c) * c.in_c, 0.0);
    for (size_t k = 0; k < weight_sum_.size(); ++k)
      for (int t = 0; t < 9; ++t) weight_sum_[k] += std::abs(d.weights[k * 9 + t]);
  }
  double operator()(int oc, int y, int x) const {
    const int t = y / 4 * tiles_x_ + x / 4;
    double mag = std::abs(d_.bias[oc]);
    for (int ic = 0; ic < c_.in_c; ++ic)
      mag += weight_sum_[static_cast<size_t>(oc) * c_.in_c + ic] * tile_max_[static_cast<size_t>(ic) * tiles_ + t];
    return mag;
  }

 private:
  const Case& c_;
  const Data& d_;
  int tiles_x_, tiles_;
  std::vector<double> tile_max_, weight_sum_;
};

// Runs `kernel` on output channels [0, out_c) in one call, or in calls of `range` channels (a
// multiple of 8) with offset weights, bias and output, as the generated graph splits it.
void run(const WinoKernel& kernel, const Case& c, const Data& d, int range, float* out) {
  std::vector<float> scratch(kernel.scratch_floats(c.in_c), NAN);
  const size_t plane = static_cast<size_t>(c.h) * c.w;
  const int tiles = winograd::tile_count(c.h, c.w);
  for (int b = 0; b < c.out_c; b += range) {
    const int e = std::min(c.out_c, b + range);
    kernel.fn(c.in_c, c.h, c.w, d.in.data(), e - b, d.packed.data() + static_cast<size_t>(b) * c.in_c * 36,
              d.packed_bias.data() + b, out + b * plane, c.out_min, c.out_max, 0, tiles, scratch.data());
  }
}

// The same in calls of `range` tiles, every output channel, as the generated graph's tile split.
void run_tiles(const WinoKernel& kernel, const Case& c, const Data& d, int range, float* out) {
  std::vector<float> scratch(kernel.scratch_floats(c.in_c), NAN);
  const int tiles = winograd::tile_count(c.h, c.w);
  for (int b = 0; b < tiles; b += range)
    kernel.fn(c.in_c, c.h, c.w, d.in.data(), c.out_c, d.packed.data(), d.packed_bias.data(), out, c.out_min,
              c.out_max, b, std::min(tiles, b + range), scratch.data());
}

double g_worst_ratio = 0.0;          // the largest |error| / bound seen, printed at the end
double g_worst_generic_ratio = 0.0;  // the same against the generic kernel, / FLT_EPSILON sqrt(K) magnitude

void check(const WinoKernel& kernel, const Case& c) {
  SCOPED_TRACE(std::string(kernel.name) + " " + c.text());
  const Data d = make_data(c);
  const size_t n = static_cast<size_t>(c.out_c) * c.h * c.w;
  GuardedBuffer out(n, testing::kOutputGuard);
  run(kernel, c, d, c.out_c, out.data());
  ASSERT_TRUE(out.guards_intact()) << "kernel wrote outside its output";
  std::vector<double> ref, magnitude;
  reference::conv2d(c.in_c, c.h, c.w, d.in.data(), c.out_c, 3, 1, d.weights.data(), d.bias.data(), ref, magnitude);
  const double scale = winograd::kWinogradErrorFactor * FLT_EPSILON * std::sqrt(9.0 * c.in_c + 1);
  const TileMagnitude tile_magnitude(c, d);
  for (int oc = 0; oc < c.out_c; ++oc)
    for (int y = 0; y < c.h; ++y)
      for (int x = 0; x < c.w; ++x) {
        const size_t i = (static_cast<size_t>(oc) * c.h + y) * c.w + x;
        const double bound = scale * tile_magnitude(oc, y, x);
        const double err = std::abs(out.data()[i] - reference::clamp(ref[i], c.out_min, c.out_max));
        g_worst_ratio = std::max(g_worst_ratio, err / bound);
        ASSERT_LE(err, bound) << "at oc=" << oc << " y=" << y << " x=" << x;
      }
  if (kernel.generic_factor > 0.0f) {
    std::vector<float> generic(n);
    run(wino_kernels()[0], c, d, c.out_c, generic.data());
    const double unit = FLT_EPSILON * std::sqrt(9.0 * c.in_c + 1);
    for (int oc = 0; oc < c.out_c; ++oc)
      for (int y = 0; y < c.h; ++y)
        for (int x = 0; x < c.w; ++x) {
          const size_t i = (static_cast<size_t>(oc) * c.h + y) * c.w + x;
          const double mag = unit * tile_magnitude(oc, y, x);
          const double err = std::abs(static_cast<double>(out.data()[i]) - generic[i]);
          g_worst_generic_ratio = std::max(g_worst_generic_ratio, err / mag);
          ASSERT_LE(err, kernel.generic_factor * mag) << "vs generic at oc=" << oc << " y=" << y << " x=" << x;
        }
  }
  // Ranges of 8 and 16 output channels (the threads' split) give the same bits.
  for (int range : {8, 16}) {
    if (range >= c.out_c) continue;
    std::vector<float> split(n);
    run(kernel, c, d, range, split.data());
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(split[i], out.data()[i]) << "range " << range << " at " << i;
  }
  // Ranges of tiles too: single tiles, one GEMM width, ranges ending inside a 12- or 16-tile
  // block, and past one, whether or not they end on a row of tiles.
  for (int range : {1, 4, 5, 13, 17, 28, 36}) {
    if (range >= winograd::tile_count(c.h, c.w)) continue;
    GuardedBuffer split(n, testing::kOutputGuard);
    run_tiles(kernel, c, d, range, split.data());
    ASSERT_TRUE(split.guards_intact()) << "tile range " << range << " wrote outside its output";
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(split.data()[i], out.data()[i]) << "tile range " << range << " at " << i;
  }
}

TEST(Winograd, EveryTileTail) {
  for (const WinoKernel& k : wino_kernels())
    for (int h : {1, 2, 3, 4, 5, 6, 7, 8, 9, 12})
      for (int w : {1, 2, 3, 4, 5, 7, 8, 9, 13, 16, 17, 47, 48, 49, 53}) {
        check(k, {3, 5, h, w});
        if (::testing::Test::HasFatalFailure()) return;
      }
}

TEST(Winograd, ChannelBlocksAndClamps) {
  const int channels[][2] = {{1, 1}, {1, 8}, {8, 3}, {13, 13}, {2, 17}, {9, 16}, {24, 24}, {40, 7}};
  for (const WinoKernel& k : wino_kernels())
    for (const auto& ch : channels) {
      check(k, {ch[0], ch[1], 9, 30});
      Case relu{ch[0], ch[1], 6, 13};
      relu.out_min = 0.0f;
      check(k, relu);
      Case clamp{ch[0], ch[1], 5, 50};
      clamp.out_min = -0.5f;
      clamp.out_max = 0.75f;
      check(k, clamp);
      if (::testing::Test::HasFatalFailure()) return;
    }
}

// XFeat's 3x3 stride-1 layers that the NEON table row serves, at 480x360 (network 480x352): block2,
// block4 (block3.1 and block_fusion have its channels at 44x60) and block5.
TEST(Winograd, XFeatLayerShapes) {
  const Case layers[] = {{24, 24, 88, 120}, {64, 64, 22, 30}, {128, 128, 11, 15}};
  for (const WinoKernel& k : wino_kernels())
    for (const Case& c : layers) {
      check(k, c);
      if (::testing::Test::HasFatalFailure()) return;
    }
  std::printf("largest error / bound: %.3f (kWinogradErrorFactor %g)\n", g_worst_ratio,
              static_cast<double>(winograd::kWinogradErrorFactor));
  std::printf("largest |simd - generic| / (FLT_EPSILON sqrt(K) magnitude): %.3f\n", g_worst_generic_ratio);
}

}  // namespace
}  // namespace xfeat::kernels
