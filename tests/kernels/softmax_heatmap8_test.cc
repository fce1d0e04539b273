// f32_softmax_heatmap8__generic: PyTorch's softmax + the reference's permute/reshape on a small
// grid, then the naive double reference on odd grids and the XFeat 44x60 cell grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/naive_reference.h"
#include "tests/kernels/torch_expected.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

constexpr int kLogits = 65;

TEST(F32SoftmaxHeatmap8Generic, MatchesTorch) {
  const std::vector<float> logits = pattern(kLogits * 2 * 2, 4.0f);
  GuardedBuffer heat(16 * 16, kOutputGuard);
  f32_softmax_heatmap8__generic(2, 2, logits.data(), heat.data(), 0, 2);
  ASSERT_TRUE(heat.guards_intact());
  // ATen's vectorised exp and ours differ by ~1 ulp; probabilities are below 1.
  for (size_t i = 0; i < heat.size(); ++i) {
    ASSERT_NEAR(heat[i], torch_expected::kSoftmaxHeatmap2x2[i], 1e-7f) << "heat pixel " << i;
  }
}

TEST(F32SoftmaxHeatmap8Generic, MatchesReference) {
  std::mt19937 rng(kSeed);
  for (int h : {1, 2, 3, 7, 44}) {
    for (int w : {1, 2, 5, 13, 60}) {
      GuardedBuffer logits(static_cast<size_t>(kLogits) * h * w);
      // Large logits: without the max subtraction exp would overflow.
      fill_uniform(logits.data(), logits.size(), -100.0f, 100.0f, rng);
      GuardedBuffer heat(static_cast<size_t>(64) * h * w, kOutputGuard);
      // In two row ranges (the graph's row split), the first possibly empty.
      f32_softmax_heatmap8__generic(h, w, logits.data(), heat.data(), 0, h / 2);
      f32_softmax_heatmap8__generic(h, w, logits.data(), heat.data(), h / 2, h);
      ASSERT_TRUE(heat.guards_intact()) << "h=" << h << " w=" << w;
      std::vector<double> ref;
      reference::softmax_heatmap8(h, w, logits.data(), ref);
      const size_t plane = static_cast<size_t>(h) * w;
      for (size_t i = 0; i < ref.size(); ++i) {
        // exp's argument l - max is rounded to float: relative error |l - max| * 2^-24 in exp,
        // up to 1.2e-5 for these logits (l - max down to -200), on top of ~1e-6 from exp, the sum
        // and the division. Which elements come close depends on the sampled logits, and
        // uniform_real_distribution rounds differently where the compiler fuses its a * b + c
        // (aarch64), so the bound must hold for any sample, not just x86-64's.
        const size_t row = i / (static_cast<size_t>(w) * 8), col = i % (static_cast<size_t>(w) * 8);
        const size_t cell = (row / 8) * w + col / 8, k = (row % 8) * 8 + col % 8;
        float max_logit = logits[cell];
        for (int c = 1; c < kLogits; ++c) max_logit = std::max(max_logit, logits[c * plane + cell]);
        const double arg = std::fabs(static_cast<double>(logits[k * plane + cell]) - max_logit);
        const double tolerance = (1e-6 + 1.2e-7 * arg) * ref[i] + 1e-30;
        ASSERT_NEAR(heat[i], ref[i], tolerance) << "h=" << h << " w=" << w << " heat pixel " << i;
      }
    }
  }
}

}  // namespace
}  // namespace xfeat::kernels
