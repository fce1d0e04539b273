// Builder-style tester for the convolution kernels (after XNNPACK's GemmMicrokernelTester):
//   ConvTester().kernel_size(3).stride(2).in_c(3).out_c(5).h(7).w(13).relu().Test(kernel);
// fills seeded random data, runs the kernel between guard zones, and compares every output with
// the naive double-precision reference. The tolerance grows with the reduction length; a failure
// prints every parameter.
#pragma once

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/naive_reference.h"

namespace xfeat::kernels::testing {

using Conv3x3Fn = void (*)(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                           const float* bias, float* out, float out_min, float out_max);
using Conv1x1Fn = void (*)(int in_c, int pixels, const float* in, int out_c, const float* weights,
                           const float* bias, float* out, float out_min, float out_max);

class ConvTester {
 public:
  ConvTester& kernel_size(int k) { kernel_ = k; return *this; }
  ConvTester& stride(int s) { stride_ = s; return *this; }
  ConvTester& in_c(int c) { in_c_ = c; return *this; }
  ConvTester& out_c(int c) { out_c_ = c; return *this; }
  ConvTester& h(int v) { h_ = v; return *this; }
  ConvTester& w(int v) { w_ = v; return *this; }
  ConvTester& clamp(float lo, float hi) { out_min_ = lo; out_max_ = hi; return *this; }
  ConvTester& relu() { return clamp(0.0f, INFINITY); }
  ConvTester& seed(uint32_t s) { seed_ = s; return *this; }

  int out_h() const { return reference::conv_out_size(h_, kernel_, stride_); }
  int out_w() const { return reference::conv_out_size(w_, kernel_, stride_); }

  std::string params() const {
    char text[200];
    std::snprintf(text, sizeof(text), "conv%dx%ds%d in_c=%d out_c=%d h=%d w=%d clamp=[%g, %g] seed=%u", kernel_,
                  kernel_, stride_, in_c_, out_c_, h_, w_, out_min_, out_max_, seed_);
    return text;
  }

  void Test(Conv3x3Fn conv) const {
    ASSERT_EQ(kernel_, 3) << params();
    Run([&](const float* in, const float* wt, const float* b, float* out) {
      conv(in_c_, h_, w_, in, out_c_, wt, b, out, out_min_, out_max_);
    });
  }

  void Test(Conv1x1Fn conv) const {
    ASSERT_EQ(kernel_, 1) << params();
    ASSERT_EQ(stride_, 1) << params();
    Run([&](const float* in, const float* wt, const float* b, float* out) {
      conv(in_c_, h_ * w_, in, out_c_, wt, b, out, out_min_, out_max_);
    });
  }

 private:
  template <typename RunKernel>
  void Run(RunKernel run_kernel) const {
    std::mt19937 rng(seed_);
    GuardedBuffer in(static_cast<size_t>(in_c_) * h_ * w_);
    std::vector<float> weights(static_cast<size_t>(out_c_) * in_c_ * kernel_ * kernel_);
    std::vector<float> bias(out_c_);
    GuardedBuffer out(static_cast<size_t>(out_c_) * out_h() * out_w(), kOutputGuard);
    fill_uniform(in.data(), in.size(), -1.0f, 1.0f, rng);
    fill_uniform(weights.data(), weights.size(), -1.0f, 1.0f, rng);
    fill_uniform(bias.data(), bias.size(), -1.0f, 1.0f, rng);

    run_kernel(in.data(), weights.data(), bias.data(), out.data());

    std::vector<double> ref, magnitude;
    reference::conv2d(in_c_, h_, w_, in.data(), out_c_, kernel_, stride_, weights.data(), bias.data(), ref, magnitude);
    ASSERT_TRUE(out.guards_intact()) << "kernel wrote outside its output; " << params();
    // Float accumulation of K terms errs by at most ~K * eps * sum |terms|; random signs make it
    // far smaller, but a missing or doubled tap is ~|term| and stays far above this.
    const int reduction = in_c_ * kernel_ * kernel_ + 1;
    for (int oc = 0; oc < out_c_; ++oc) {
      for (int y = 0; y < out_h(); ++y) {
        for (int x = 0; x < out_w(); ++x) {
          const size_t i = (static_cast<size_t>(oc) * out_h() + y) * out_w() + x;
          const double expected = reference::clamp(ref[i], out_min_, out_max_);
          const double tolerance = 2.0 * FLT_EPSILON * std::sqrt(static_cast<double>(reduction)) * magnitude[i];
          ASSERT_NEAR(out[i], expected, tolerance)
              << params() << " at oc=" << oc << " y=" << y << " x=" << x << " (out " << out_h() << "x" << out_w()
              << ")";
        }
      }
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
};

}  // namespace xfeat::kernels::testing
