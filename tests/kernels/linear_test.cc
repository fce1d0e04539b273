// f32_linear__generic against PyTorch's F.linear on a small case and against a naive double
// reference on every row tail of the 8-row block, output tails of the 64-output block, the
// fine_matcher's shapes and each clamp mode. Tolerance grows with the reduction length.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "runtime/kernels/generic/kernels.h"
#include "runtime/kernels/weight_layout.h"
#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/torch_expected_star.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

class LinearTester {
 public:
  LinearTester& rows(int v) { rows_ = v; return *this; }
  LinearTester& in_dim(int v) { in_ = v; return *this; }
  LinearTester& out_dim(int v) { out_ = v; return *this; }
  LinearTester& clamp(float lo, float hi) { lo_ = lo; hi_ = hi; return *this; }
  LinearTester& relu() { return clamp(0.0f, INFINITY); }

  std::string params() const {
    char text[160];
    std::snprintf(text, sizeof(text), "linear rows=%d in=%d out=%d clamp=[%g, %g] seed=%u", rows_, in_, out_, lo_,
                  hi_, kSeed);
    return text;
  }

  void Test() const {
    std::mt19937 rng(kSeed);
    GuardedBuffer in(static_cast<size_t>(rows_) * in_), w(static_cast<size_t>(out_) * in_), b(out_);
    fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
    fill_uniform(w.data(), w.size(), -1.0f, 1.0f, rng);
    fill_uniform(b.data(), b.size(), -1.0f, 1.0f, rng);
    // The generic kernel's layout, [in][out], packed as codegen packs it.
    GuardedBuffer w_t(w.size()), b_t(b.size());
    pack_linear_weights(WeightLayout::kTransposed, out_, in_, w.data(), b.data(), w_t.data(), b_t.data());
    GuardedBuffer out(static_cast<size_t>(rows_) * out_, kOutputGuard);
    f32_linear__generic(rows_, in_, in.data(), out_, w_t.data(), b_t.data(), out.data(), lo_, hi_);
    ASSERT_TRUE(out.guards_intact()) << params();
    for (int r = 0; r < rows_; ++r)
      for (int o = 0; o < out_; ++o) {
        double sum = b[o], magnitude = std::fabs(b[o]);
        for (int i = 0; i < in_; ++i) {
          const double term = double(in[static_cast<size_t>(r) * in_ + i]) * w[static_cast<size_t>(o) * in_ + i];
          sum += term;
          magnitude += std::fabs(term);
        }
        const double expected = std::min(std::max(sum, double(lo_)), double(hi_));
        // float accumulation of in_ + 1 terms: a few ulps of the summed magnitudes per term.
        const double tolerance = 2.0 * (in_ + 1) * magnitude * 6e-8 + 1e-30;
        ASSERT_NEAR(out[static_cast<size_t>(r) * out_ + o], expected, tolerance)
            << params() << " at row " << r << " output " << o;
      }
  }

 private:
  int rows_ = 1, in_ = 1, out_ = 1;
  float lo_ = -INFINITY, hi_ = INFINITY;
};

TEST(F32LinearGeneric, MatchesTorch) {
  const int rows = 3, in_dim = 10, out_dim = 6;
  std::vector<float> x(rows * in_dim), w(out_dim * in_dim), w_t(out_dim * in_dim), b(out_dim), b_t(out_dim);
  for (int k = 0; k < rows * in_dim; ++k) x[k] = pattern_value(2000 + k);
  for (int k = 0; k < out_dim * in_dim; ++k) w[k] = pattern_value(k, 0.5f);
  for (int k = 0; k < out_dim; ++k) b[k] = pattern_value(1000 + k, 0.25f);
  pack_linear_weights(WeightLayout::kTransposed, out_dim, in_dim, w.data(), b.data(), w_t.data(), b_t.data());
  std::vector<float> out(rows * out_dim);
  f32_linear__generic(rows, in_dim, x.data(), out_dim, w_t.data(), b_t.data(), out.data(), -INFINITY, INFINITY);
  for (int k = 0; k < rows * out_dim; ++k) EXPECT_NEAR(out[k], torch_expected::kLinear3x10To6[k], 1e-6f) << k;
  f32_linear__generic(rows, in_dim, x.data(), out_dim, w_t.data(), b_t.data(), out.data(), 0.0f, INFINITY);
  for (int k = 0; k < rows * out_dim; ++k) EXPECT_NEAR(out[k], torch_expected::kLinearRelu3x10To6[k], 1e-6f) << k;
}

TEST(F32LinearGeneric, RowAndOutputTails) {
  for (int rows : {1, 2, 7, 8, 9, 17})
    for (int out_dim : {1, 5, 63, 64, 65, 130})
      for (int in_dim : {1, 3, 16, 37}) {
        LinearTester().rows(rows).in_dim(in_dim).out_dim(out_dim).Test();
        if (HasFatalFailure()) return;
      }
}

TEST(F32LinearGeneric, FineMatcherShapes) {
  LinearTester().rows(19).in_dim(128).out_dim(512).relu().Test();
  LinearTester().rows(9).in_dim(512).out_dim(512).relu().Test();
  LinearTester().rows(130).in_dim(512).out_dim(64).Test();
}

TEST(F32LinearGeneric, FusedClamp) {
  LinearTester().rows(11).in_dim(9).out_dim(70).relu().Test();
  LinearTester().rows(11).in_dim(9).out_dim(70).clamp(-0.25f, 0.5f).Test();
}

}  // namespace
}  // namespace xfeat::kernels
