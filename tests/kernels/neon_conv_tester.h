// Tester for the NEON convolution kernels (aarch64 only): runs the generic kernel (the
// specification) on OIHW weights and the NEON kernel on the same weights packed as the codegen
// packs them (weight_layout.h), then compares every output:
//
//   |neon - generic| <= 4 * FLT_EPSILON * sqrt(K) * (|bias| + sum |w * x|),  K = in_c * k * k + 1
//
// (kernels_neon.h). The magnitude term is the generic kernel run on |in|, |w|, |bias|, so the
// check is cheap enough for XFeat's full layer shapes. Inputs carry NaN guards (a read outside
// the tensor poisons results), outputs value guards (a write outside is caught). A failure prints
// every parameter.
//   NeonConvTester().kernel_size(3).stride(2).in_c(13).out_c(9).h(7).w(29).relu().Test();
#pragma once

#include <gtest/gtest.h>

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
#include "tests/kernels/naive_reference.h"

namespace xfeat::kernels::testing {

class NeonConvTester {
 public:
  NeonConvTester& kernel_size(int k) { kernel_ = k; return *this; }
  NeonConvTester& stride(int s) { stride_ = s; return *this; }
  NeonConvTester& in_c(int c) { in_c_ = c; return *this; }
  NeonConvTester& out_c(int c) { out_c_ = c; return *this; }
  NeonConvTester& h(int v) { h_ = v; return *this; }
  NeonConvTester& w(int v) { w_ = v; return *this; }
  NeonConvTester& clamp(float lo, float hi) { out_min_ = lo; out_max_ = hi; return *this; }
  NeonConvTester& relu() { return clamp(0.0f, INFINITY); }
  NeonConvTester& seed(uint32_t s) { seed_ = s; return *this; }
  NeonConvTester& label(std::string l) { label_ = std::move(l); return *this; }

  int out_h() const { return reference::conv_out_size(h_, kernel_, stride_); }
  int out_w() const { return reference::conv_out_size(w_, kernel_, stride_); }

  std::string kernel_name() const {
    if (kernel_ == 1) return "f32_conv1x1__neon_8x12";
    return stride_ == 1 ? "f32_conv3x3s1p1__neon_8x12" : "f32_conv3x3s2p1__neon_8x12";
  }

  std::string params() const {
    char text[256];
    std::snprintf(text, sizeof(text), "%s%s%s: conv%dx%ds%d in_c=%d out_c=%d h=%d w=%d clamp=[%g, %g] seed=%u",
                  label_.c_str(), label_.empty() ? "" : " ", kernel_name().c_str(), kernel_, kernel_, stride_, in_c_,
                  out_c_, h_, w_, out_min_, out_max_, seed_);
    return text;
  }

  void Test() const {
    ASSERT_TRUE(kernel_ == 1 || kernel_ == 3) << params();
    ASSERT_TRUE(kernel_ == 3 || stride_ == 1) << params();
    const int taps = kernel_ * kernel_;
    const size_t out_size = static_cast<size_t>(out_c_) * out_h() * out_w();
    std::mt19937 rng(seed_);
    GuardedBuffer in(static_cast<size_t>(in_c_) * h_ * w_);
    std::vector<float> weights(static_cast<size_t>(out_c_) * in_c_ * taps);
    std::vector<float> bias(out_c_);
    fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
    fill_uniform(weights.data(), weights.size(), -1.0f, 1.0f, rng);
    fill_uniform(bias.data(), bias.size(), -1.0f, 1.0f, rng);

    constexpr WeightLayout kLayout = WeightLayout::kOutputBlocked8;
    GuardedBuffer packed_w(packed_weight_floats(kLayout, out_c_, in_c_, taps));
    GuardedBuffer packed_b(packed_bias_floats(kLayout, out_c_));
    pack_conv_weights(kLayout, out_c_, in_c_, taps, weights.data(), bias.data(), packed_w.data(), packed_b.data());

    GuardedBuffer expected(out_size, kOutputGuard);
    GuardedBuffer got(out_size, kOutputGuard);
    run_generic(in.data(), weights.data(), bias.data(), expected.data(), out_min_, out_max_);
    run_neon(in.data(), packed_w.data(), packed_b.data(), got.data());
    ASSERT_TRUE(got.guards_intact()) << "NEON kernel wrote outside its output; " << params();

    // Error scale: the generic kernel on magnitudes, unclamped.
    const GuardedBuffer abs_in = absolute_values(in.data(), in.size());
    const GuardedBuffer abs_w = absolute_values(weights.data(), weights.size());
    const GuardedBuffer abs_b = absolute_values(bias.data(), bias.size());
    GuardedBuffer magnitude(out_size, kOutputGuard);
    run_generic(abs_in.data(), abs_w.data(), abs_b.data(), magnitude.data(), -INFINITY, INFINITY);

    const double reduction = static_cast<double>(in_c_) * taps + 1;
    for (int oc = 0; oc < out_c_; ++oc) {
      for (int y = 0; y < out_h(); ++y) {
        for (int x = 0; x < out_w(); ++x) {
          const size_t i = (static_cast<size_t>(oc) * out_h() + y) * out_w() + x;
          const double tolerance = 4.0 * FLT_EPSILON * std::sqrt(reduction) * magnitude[i];
          ASSERT_NEAR(got[i], expected[i], tolerance)
              << params() << " at oc=" << oc << " y=" << y << " x=" << x << " (out " << out_h() << "x" << out_w()
              << ")";
        }
      }
    }
  }

 private:
  void run_generic(const float* in, const float* wt, const float* b, float* out, float lo, float hi) const {
    if (kernel_ == 1) {
      f32_conv1x1__generic(in_c_, h_ * w_, in, out_c_, wt, b, out, lo, hi);
    } else if (stride_ == 1) {
      f32_conv3x3s1p1__generic(in_c_, h_, w_, in, out_c_, wt, b, out, lo, hi);
    } else {
      f32_conv3x3s2p1__generic(in_c_, h_, w_, in, out_c_, wt, b, out, lo, hi);
    }
  }

  void run_neon(const float* in, const float* wt, const float* b, float* out) const {
    if (kernel_ == 1) {
      f32_conv1x1__neon_8x12(in_c_, h_ * w_, in, out_c_, wt, b, out, out_min_, out_max_);
    } else if (stride_ == 1) {
      f32_conv3x3s1p1__neon_8x12(in_c_, h_, w_, in, out_c_, wt, b, out, out_min_, out_max_);
    } else {
      f32_conv3x3s2p1__neon_8x12(in_c_, h_, w_, in, out_c_, wt, b, out, out_min_, out_max_);
    }
  }

  int kernel_ = 3;
  int stride_ = 1;
  int in_c_ = 1;
  int out_c_ = 1;
  int h_ = 1;
  int w_ = 1;
  float out_min_ = -INFINITY;
  float out_max_ = INFINITY;
  uint32_t seed_ = kSeed;
  std::string label_;
};

}  // namespace xfeat::kernels::testing
