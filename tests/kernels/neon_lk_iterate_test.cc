// f32_lk_iterate__neon_x4 against the generic kernel: the same templates (f32_lk_template) and
// guesses on a smooth random texture and a copy shifted by a sub-pixel amount, with an exposure
// change, for window sizes with every row tail (n mod 4 = 0..3). Tolerance (kernels_neon.h): where
// the generic kernel converges, the same status and iteration count, positions within 1e-3 level
// pixels, correlation within 1e-4 (the few points that oscillate until the iteration budget end
// wherever rounding leaves them, and are not compared).
#include <gtest/gtest.h>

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
  std::vector<float> pixels;
  LkPlane view;
  Plane(unsigned seed, double dx, double dy, float gain, float bias) : pixels((kW + 2 * kPad) * (kH + 2 * kPad)) {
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
    view.data = pixels.data() + kPad * (kW + 2 * kPad) + kPad;
    view.width = kW, view.height = kH, view.stride = kW + 2 * kPad, view.pad = kPad;
  }
};

TEST(NeonLkIterate, MatchesGenericWithinTolerance) {
  const Plane prev(21, 0, 0, 1.0f, 0.0f), cur(21, 1.37, -0.81, 0.9f, 12.0f);
  int compared = 0, unconverged = 0;
  for (int hw : {1, 2, 3, 4, 5, 7, 10}) {
    std::vector<float> scratch(lk_scratch_floats(hw));
    LkParams params;
    params.half_window = hw;
    for (float y = 20.3f; y < kH - 20; y += 13.7f)
      for (float x = 20.6f; x < kW - 20; x += 11.3f) {
        SCOPED_TRACE(::testing::Message() << "half_window " << hw << " at " << x << "," << y);
        LkTemplate t;
        f32_lk_template__generic(prev.view, x, y, hw, scratch.data(), &t);
        LkResult g, n;
        f32_lk_iterate__generic(cur.view, t, scratch.data(), x + 0.5f, y - 0.5f, params, &g);
        f32_lk_iterate__neon_x4(cur.view, t, scratch.data(), x + 0.5f, y - 0.5f, params, &n);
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
        ++compared;
      }
  }
  EXPECT_GT(compared, 200);
  EXPECT_LT(unconverged, compared);
}

}  // namespace
}  // namespace xfeat::kernels
