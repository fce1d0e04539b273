// f32_lk_template__neon_x4 and f32_lk_iterate__neon_x4 against the generic kernels: the same points
// (on pixels and between them) and guesses on a smooth random texture and a copy shifted by a sub-pixel amount, with an exposure
// change, for window sizes with every row tail (n mod 4 = 0..3). Tolerance (kernels_neon.h):
// templates within 1e-5 relative (sums of both signs: of the terms' magnitudes); from the same template, where the generic kernel converges, the
// same status and iteration count, positions within 1e-3 level pixels, correlation within 1e-4 (the
// few points that oscillate until the iteration budget end wherever rounding leaves them are not
// compared); the NEON pair against the generic pair, the same status and positions within 1e-3.
// The Scharr gradients: bit-exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/generic/kernels.h"

namespace xfeat::kernels {
namespace {

constexpr int kW = 160, kH = 120, kPad = 20;

// A padded plane of a smooth texture: sum of random sinusoids, evaluated at (x + dx, y + dy).
struct Plane {
  std::vector<float> pixels, gx, gy;
  LkPlane view;
  Plane(unsigned seed, double dx, double dy, float gain, float bias)
      : pixels((kW + 2 * kPad) * (kH + 2 * kPad)), gx(pixels.size()), gy(pixels.size()) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> freq(0.05, 0.6), phase(0, 6.3);
    double fx[12], fy[12], ph[12];
    for (int k = 0; k < 12; ++k) fx[k] = freq(rng), fy[k] = freq(rng) - 0.3, ph[k] = phase(rng);
    for (int y = -kPad; y < kH + kPad; ++y)
      for (int x = -kPad; x < kW + kPad; ++x) {
        double v = 0;
        for (int k = 0; k < 12; ++k) v += std::sin(fx[k] * (x + dx) + fy[k] * (y + dy) + ph[k]);
        pixels[(y + kPad) * (kW + 2 * kPad) + x + kPad] = static_cast<float>(gain * (128 + 30 * v) + bias);
      }
    const int stride = kW + 2 * kPad, origin = kPad * stride + kPad, first = -(kPad - 1) * (stride + 1);
    f32_scharr_gradients__generic(kH + 2 * (kPad - 1), kW + 2 * (kPad - 1), pixels.data() + origin + first, stride,
                                  gx.data() + origin + first, gy.data() + origin + first);
    view.data = pixels.data() + origin, view.gx = gx.data() + origin, view.gy = gy.data() + origin;
    view.width = kW, view.height = kH, view.stride = kW + 2 * kPad, view.pad = kPad;
  }
};

TEST(NeonLk, MatchesGenericWithinTolerance) {
  const Plane prev(21, 0, 0, 1.0f, 0.0f), cur(21, 1.37, -0.81, 0.9f, 12.0f);
  int compared = 0, unconverged = 0;
  for (int hw : {1, 2, 3, 4, 5, 7, 10}) {
    LkParams params;
    params.half_window = hw;
    std::vector<float> scratch(lk_template_scratch_floats(hw)), scratch_neon(scratch.size());
    int k = 0;
    for (int iy = 20; iy < kH - 20; iy += 13)
      for (int ix = 20; ix < kW - 20; ix += 11) {
        // Every other point on a pixel (the template in place), the others resampled.
        const float x = ix + (k % 2 ? 0.37f : 0.0f), y = iy + (k % 2 ? -0.21f : 0.0f);
        ++k;
        SCOPED_TRACE(::testing::Message() << "half_window " << hw << " at " << x << "," << y);
        LkTemplate t, tn;
        f32_lk_template__generic(prev.view, x, y, hw, scratch.data(), &t);
        f32_lk_template__neon_x4(prev.view, x, y, hw, scratch_neon.data(), &tn);
        ASSERT_EQ(tn.degenerate, t.degenerate);
        ASSERT_EQ(tn.stride, t.stride);
        for (int j = 0; j < 2 * hw + 1; ++j)
          for (int i = 0; i < 2 * hw + 1; ++i) {
            const int at = j * t.stride + i;
            ASSERT_NEAR(tn.values[at], t.values[at], 1e-3f);
            ASSERT_NEAR(tn.gx[at], t.gx[at], 1e-3f);
            ASSERT_NEAR(tn.gy[at], t.gy[at], 1e-3f);
          }
        const auto near = [](float a, float b) { return std::fabs(a - b) <= 1e-5f * std::max(std::fabs(b), 1.0f); };
        EXPECT_PRED2(near, tn.mean, t.mean);
        EXPECT_PRED2(near, tn.variance, t.variance);
        EXPECT_PRED2(near, tn.min_eigenvalue, t.min_eigenvalue);
        // Sums of both signs: relative to the sum of the terms' magnitudes.
        double abs_gxi = 0, abs_gyi = 0;
        for (int j = 0; j < 2 * hw + 1; ++j)
          for (int i = 0; i < 2 * hw + 1; ++i) {
            const int at = j * t.stride + i;
            abs_gxi += std::fabs(t.gx[at] * (t.values[at] - t.mean));
            abs_gyi += std::fabs(t.gy[at] * (t.values[at] - t.mean));
          }
        EXPECT_NEAR(tn.sum_gxi, t.sum_gxi, 1e-5 * abs_gxi);
        EXPECT_NEAR(tn.sum_gyi, t.sum_gyi, 1e-5 * abs_gyi);
        EXPECT_NEAR(tn.inv_a11, t.inv_a11, 1e-5f * std::fabs(t.inv_a11) + 1e-9f);
        EXPECT_NEAR(tn.inv_a22, t.inv_a22, 1e-5f * std::fabs(t.inv_a22) + 1e-9f);
        EXPECT_NEAR(tn.inv_a12, t.inv_a12, 1e-5f * std::max(std::fabs(t.inv_a11), std::fabs(t.inv_a22)));
        LkResult g, n, pair;
        f32_lk_iterate__generic(cur.view, t, x + 0.5f, y - 0.5f, params, &g);
        f32_lk_iterate__neon_x4(cur.view, t, x + 0.5f, y - 0.5f, params, &n);
        f32_lk_iterate__neon_x4(cur.view, tn, x + 0.5f, y - 0.5f, params, &pair);
        // Oscillating to (or near) the budget: rounding decides where it stops.
        if (g.status != kLkConverged || g.iterations >= params.max_iterations - 2) {
          ++unconverged;
          continue;
        }
        ASSERT_EQ(n.status, g.status);
        EXPECT_EQ(n.iterations, g.iterations);
        EXPECT_NEAR(n.x, g.x, 1e-3f);
        EXPECT_NEAR(n.y, g.y, 1e-3f);
        EXPECT_NEAR(n.correlation, g.correlation, 1e-4f);
        ASSERT_EQ(pair.status, g.status);
        EXPECT_NEAR(pair.x, g.x, 1e-3f);
        EXPECT_NEAR(pair.y, g.y, 1e-3f);
        ++compared;
      }
  }
  EXPECT_GT(compared, 200);
  EXPECT_LT(unconverged, compared);
}

// The gradients the templates sample: bit-exact with the generic kernel, for widths with every
// tail (w mod 8) and random values of both signs.
TEST(NeonScharr, BitExactWithGeneric) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> value(-300.0f, 300.0f);
  for (int w : {1, 2, 3, 7, 8, 9, 15, 16, 17, 23, 502}) {
    const int h = 5, stride = w + 6;
    std::vector<float> plane(static_cast<size_t>(stride) * (h + 2));
    for (float& v : plane) v = value(rng);
    const float* in = plane.data() + stride + 3;  // row 0, column 0: one row and three columns around
    std::vector<float> gx(plane.size(), -1.0f), gy(gx), nx(gx), ny(gx);
    f32_scharr_gradients__generic(h, w, in, stride, gx.data(), gy.data());
    f32_scharr_gradients__neon_x8(h, w, in, stride, nx.data(), ny.data());
    EXPECT_EQ(gx, nx) << "width " << w;  // also: nothing written outside the h x w outputs
    EXPECT_EQ(gy, ny) << "width " << w;
  }
}

}  // namespace
}  // namespace xfeat::kernels
