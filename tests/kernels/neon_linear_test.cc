// f32_linear__neon_8x8 against f32_linear__generic (the specification), aarch64 only: every tail
// of the 8x8 register tile (rows % 8, out_dim % 8, in_dim % 4), shapes drawn at random from a
// fixed seed, the fine_matcher's five layers at the matcher's chunk of 128 rows, and each clamp
// mode. Each kernel reads its weights packed by pack_linear_weights in the layout codegen picks for
// it (kernel_selection.h). Tolerance (kernels_neon.h), per output:
//
//   |neon - generic| <= 4 * FLT_EPSILON * sqrt(in_dim + 1) * (|bias| + sum |w * x|)
//
// the magnitude being the generic kernel run on |in|, |w|, |bias|. Inputs carry NaN guards (a read
// outside the tensor poisons results), outputs value guards (a write outside is caught); a
// failure prints every parameter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/generic/kernels.h"
#include "runtime/kernels/weight_layout.h"
#include "tests/kernels/kernel_test_data.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

// The largest |neon - generic| and its share of the tolerance over the shapes a test ran.
struct Agreement {
  double max_abs_error = 0.0;
  double max_tolerance_share = 0.0;
  void add(const Agreement& a) {
    max_abs_error = std::max(max_abs_error, a.max_abs_error);
    max_tolerance_share = std::max(max_tolerance_share, a.max_tolerance_share);
  }
  void print(const char* what) const {
    std::printf("%s: max |neon - generic| = %.3g, %.3f of the tolerance\n", what, max_abs_error, max_tolerance_share);
  }
};

class NeonLinearTester {
 public:
  NeonLinearTester& rows(int v) { rows_ = v; return *this; }
  NeonLinearTester& in_dim(int v) { in_ = v; return *this; }
  NeonLinearTester& out_dim(int v) { out_ = v; return *this; }
  NeonLinearTester& clamp(float lo, float hi) { lo_ = lo; hi_ = hi; return *this; }
  NeonLinearTester& relu() { return clamp(0.0f, INFINITY); }
  NeonLinearTester& seed(uint32_t s) { seed_ = s; return *this; }

  std::string params() const {
    char text[192];
    std::snprintf(text, sizeof(text), "f32_linear__neon_8x8: rows=%d in_dim=%d out_dim=%d clamp=[%g, %g] seed=%u",
                  rows_, in_, out_, lo_, hi_, seed_);
    return text;
  }

  // Adds this shape's agreement to *agreement; fails the test past the tolerance.
  void Test(Agreement* agreement) const {
    std::mt19937 rng(seed_);
    GuardedBuffer in(static_cast<size_t>(rows_) * in_);
    std::vector<float> weights(static_cast<size_t>(out_) * in_), bias(out_);  // as torch: [out][in]
    fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
    fill_uniform(weights.data(), weights.size(), -1.0f, 1.0f, rng);
    fill_uniform(bias.data(), bias.size(), -1.0f, 1.0f, rng);

    const size_t out_size = static_cast<size_t>(rows_) * out_;
    GuardedBuffer expected(out_size, kOutputGuard), got(out_size, kOutputGuard), magnitude(out_size, kOutputGuard);
    run(WeightLayout::kTransposed, in.data(), weights.data(), bias.data(), expected.data(), lo_, hi_);
    run(WeightLayout::kOutputBlocked8, in.data(), weights.data(), bias.data(), got.data(), lo_, hi_);
    ASSERT_TRUE(got.guards_intact()) << "NEON kernel wrote outside its output; " << params();

    // Error scale: the generic kernel on magnitudes, unclamped.
    const GuardedBuffer abs_in = absolute_values(in.data(), in.size());
    const GuardedBuffer abs_w = absolute_values(weights.data(), weights.size());
    const GuardedBuffer abs_b = absolute_values(bias.data(), bias.size());
    run(WeightLayout::kTransposed, abs_in.data(), abs_w.data(), abs_b.data(), magnitude.data(), -INFINITY, INFINITY);

    const double scale = 4.0 * FLT_EPSILON * std::sqrt(static_cast<double>(in_) + 1);
    for (int r = 0; r < rows_; ++r) {
      for (int o = 0; o < out_; ++o) {
        const size_t i = static_cast<size_t>(r) * out_ + o;
        const double tolerance = scale * magnitude[i];
        const double error = std::fabs(static_cast<double>(got[i]) - expected[i]);
        ASSERT_LE(error, tolerance) << params() << " at row " << r << " output " << o << ": neon " << got[i]
                                    << ", generic " << expected[i];
        agreement->max_abs_error = std::max(agreement->max_abs_error, error);
        if (tolerance > 0) agreement->max_tolerance_share = std::max(agreement->max_tolerance_share, error / tolerance);
      }
    }
  }

 private:
  // The kernel that reads `layout` (kTransposed: generic, kOutputBlocked8: NEON) on weights packed
  // into it.
  void run(WeightLayout layout, const float* in, const float* weights, const float* bias, float* out, float lo,
           float hi) const {
    GuardedBuffer packed_w(packed_weight_floats(layout, out_, in_, 1));
    GuardedBuffer packed_b(packed_bias_floats(layout, out_));
    pack_linear_weights(layout, out_, in_, weights, bias, packed_w.data(), packed_b.data());
    if (layout == WeightLayout::kTransposed)
      f32_linear__generic(rows_, in_, in, out_, packed_w.data(), packed_b.data(), out, lo, hi);
    else
      f32_linear__neon_8x8(rows_, in_, in, out_, packed_w.data(), packed_b.data(), out, lo, hi);
  }

  int rows_ = 1, in_ = 1, out_ = 1;
  float lo_ = -INFINITY, hi_ = INFINITY;
  uint32_t seed_ = kSeed;
};

TEST(F32LinearNeon8x8, AllTileTails) {
  Agreement agreement;
  // rows % 8 = 0..7 below, at and above one tile; out_dim % 8 = 0..7; in_dim % 4 = 0..3.
  for (int rows : {1, 2, 3, 4, 5, 6, 7, 8, 9, 15, 16, 17})
    for (int out_dim : {1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 16, 23})
      for (int in_dim : {1, 2, 3, 4, 5, 7, 8, 33}) {
        NeonLinearTester().rows(rows).in_dim(in_dim).out_dim(out_dim).Test(&agreement);
        if (HasFatalFailure()) return;
      }
  agreement.print("tile tails");
}

TEST(F32LinearNeon8x8, RandomShapes) {
  std::mt19937 rng(kSeed);
  std::uniform_int_distribution<int> rows(1, 40), dim(1, 600);
  Agreement agreement;
  for (int n = 0; n < 40; ++n) {
    const int r = rows(rng), in_dim = dim(rng), out_dim = dim(rng);
    NeonLinearTester().rows(r).in_dim(in_dim).out_dim(out_dim).seed(kSeed + n).Test(&agreement);
    if (HasFatalFailure()) return;
  }
  agreement.print("40 random shapes");
}

// The fine_matcher MLP, 128-512-512-512-512-64, at StarMatcher's 128-row chunk and a partial one.
TEST(F32LinearNeon8x8, FineMatcherLayers) {
  Agreement agreement;
  const int dims[] = {128, 512, 512, 512, 512, 64};
  for (int rows : {128, 37})
    for (int l = 0; l < 5; ++l) {
      NeonLinearTester t;
      t.rows(rows).in_dim(dims[l]).out_dim(dims[l + 1]).seed(kSeed + l);
      if (l < 4) t.relu();
      t.Test(&agreement);
      if (HasFatalFailure()) return;
    }
  agreement.print("fine_matcher layers");
}

TEST(F32LinearNeon8x8, FusedClamp) {
  Agreement agreement;
  NeonLinearTester().rows(11).in_dim(9).out_dim(70).relu().Test(&agreement);
  NeonLinearTester().rows(11).in_dim(9).out_dim(70).clamp(-0.25f, 0.5f).Test(&agreement);
}

}  // namespace
}  // namespace xfeat::kernels
