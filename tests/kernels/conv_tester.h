// Builder-style tester for the convolution kernels (after XNNPACK's GemmMicrokernelTester):
//   ConvTester().kernel_size(3).stride(2).in_c(3).out_c(5).h(7).w(13).relu().Test(kernel);
// fills seeded random data, runs the kernel between guard zones, and compares every output with
// the naive double-precision reference. The tolerance grows with the reduction length; a failure
// prints every parameter. Its parameters, inputs and output check (ConvTestParams) also serve
// BlockedConvTester (blocked_conv_tester.h).
#pragma once

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "tests/kernels/kernel_test_data.h"
#include "tests/kernels/naive_reference.h"

namespace xfeat::kernels::testing {

// The last two arguments: the range of output rows (3x3) or pixels (1x1) to compute.
using Conv3x3Fn = void (*)(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                           const float* bias, float* out, float out_min, float out_max, int row_begin, int row_end);
using Conv1x1Fn = void (*)(int in_c, int pixels, const float* in, int out_c, const float* weights,
                           const float* bias, float* out, float out_min, float out_max, int pixel_begin,
                           int pixel_end);

// What ConvTester and BlockedConvTester share: the builder's parameters (the setters return the
// tester: CRTP), their text, the seeded inputs and the check of every output. Tester::params()
// prints the parameters on a failure.
template <typename Tester>
class ConvTestParams {
 public:
  Tester& kernel_size(int k) { kernel_ = k; return self(); }
  Tester& stride(int s) { stride_ = s; return self(); }
  Tester& in_c(int c) { in_c_ = c; return self(); }
  Tester& out_c(int c) { out_c_ = c; return self(); }
  Tester& h(int v) { h_ = v; return self(); }
  Tester& w(int v) { w_ = v; return self(); }
  Tester& clamp(float lo, float hi) { out_min_ = lo; out_max_ = hi; return self(); }
  Tester& relu() { return clamp(0.0f, INFINITY); }
  Tester& seed(uint32_t s) { seed_ = s; return self(); }
  // The kernel under test runs as `n` calls on consecutive, unequal ranges of output rows (3x3)
  // or pixels (1x1), as the graph's row splits call it; the result must be bit-identical to one call.
  Tester& ranges(int n) { ranges_ = n; return self(); }

  int out_h() const { return reference::conv_out_size(h_, kernel_, stride_); }
  int out_w() const { return reference::conv_out_size(w_, kernel_, stride_); }

  // "conv<k>x<k>s<s> in_c=.. out_c=.. h=.. w=.. clamp=[lo, hi] seed=..".
  std::string shape() const {
    char text[220];
    std::snprintf(text, sizeof(text), "conv%dx%ds%d in_c=%d out_c=%d h=%d w=%d clamp=[%g, %g] seed=%u ranges=%d",
                  kernel_, kernel_, stride_, in_c_, out_c_, h_, w_, out_min_, out_max_, seed_, ranges_);
    return text;
  }

 protected:
  // Input (NaN guards), OIHW weights and bias, uniform in [-1, 1], drawn in that order from seed.
  struct Inputs {
    GuardedBuffer in;
    std::vector<float> weights, bias;
  };
  Inputs make_inputs() const {
    std::mt19937 rng(seed_);
    Inputs d{GuardedBuffer(static_cast<size_t>(in_c_) * h_ * w_),
             std::vector<float>(static_cast<size_t>(out_c_) * in_c_ * kernel_ * kernel_), std::vector<float>(out_c_)};
    fill_uniform(d.in.data(), d.in.size(), -1.0f, 1.0f, rng);
    fill_uniform(d.weights.data(), d.weights.size(), -1.0f, 1.0f, rng);
    fill_uniform(d.bias.data(), d.bias.size(), -1.0f, 1.0f, rng);
    return d;
  }

  size_t out_size() const { return static_cast<size_t>(out_c_) * out_h() * out_w(); }

  // call(begin, end) over `ranges_` consecutive ranges covering the kernel's rows (3x3) or pixels
  // (1x1); boundaries at extent * i * i / ranges^2, so the ranges differ in size (some are empty).
  template <typename Call>
  void call_in_ranges(Call call) const {
    const int extent = kernel_ == 1 ? out_h() * out_w() : out_h();
    int begin = 0;
    for (int i = 1; i <= ranges_; ++i) {
      const int end = static_cast<int>(static_cast<long long>(extent) * i * i / (ranges_ * ranges_));
      call(begin, end);
      begin = end;
    }
  }
  // After a ranged run into `got`: one call on the whole extent gives the same bits.
  template <typename Call>
  void expect_same_as_one_call(const float* got, Call call) const {
    if (ranges_ == 1) return;
    GuardedBuffer whole(out_size(), kOutputGuard);
    call(whole.data(), kernel_ == 1 ? out_h() * out_w() : out_h());
    for (size_t i = 0; i < out_size(); ++i)
      ASSERT_EQ(std::memcmp(&got[i], &whole.data()[i], sizeof(float)), 0)
          << static_cast<const Tester&>(*this).params() << ": ranged calls differ from one call at " << i;
  }
  // K: the terms of one output's sum (the taps of every input channel and the bias).
  double reduction() const { return static_cast<double>(in_c_) * kernel_ * kernel_ + 1; }

  // |got[i] - expected(i)| <= tolerance(i) for every output i (CHW), the parameters and the
  // position printed on a failure.
  template <typename Expected, typename Tolerance>
  void check_outputs(const float* got, Expected expected, Tolerance tolerance) const {
    for (int oc = 0; oc < out_c_; ++oc) {
      for (int y = 0; y < out_h(); ++y) {
        for (int x = 0; x < out_w(); ++x) {
          const size_t i = (static_cast<size_t>(oc) * out_h() + y) * out_w() + x;
          ASSERT_NEAR(got[i], expected(i), tolerance(i))
              << static_cast<const Tester&>(*this).params() << " at oc=" << oc << " y=" << y << " x=" << x
              << " (out " << out_h() << "x" << out_w() << ")";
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
  int ranges_ = 1;

 private:
  Tester& self() { return static_cast<Tester&>(*this); }
};

class ConvTester : public ConvTestParams<ConvTester> {
 public:
  std::string params() const { return shape(); }

  void Test(Conv3x3Fn conv) const {
    ASSERT_EQ(kernel_, 3) << params();
    Run([&](const float* in, const float* wt, const float* b, float* out, int begin, int end) {
      conv(in_c_, h_, w_, in, out_c_, wt, b, out, out_min_, out_max_, begin, end);
    });
  }

  void Test(Conv1x1Fn conv) const {
    ASSERT_EQ(kernel_, 1) << params();
    ASSERT_EQ(stride_, 1) << params();
    Run([&](const float* in, const float* wt, const float* b, float* out, int begin, int end) {
      conv(in_c_, h_ * w_, in, out_c_, wt, b, out, out_min_, out_max_, begin, end);
    });
  }

 private:
  template <typename RunKernel>
  void Run(RunKernel run_kernel) const {
    const Inputs d = make_inputs();
    GuardedBuffer out(out_size(), kOutputGuard);
    call_in_ranges([&](int begin, int end) {
      run_kernel(d.in.data(), d.weights.data(), d.bias.data(), out.data(), begin, end);
    });
    expect_same_as_one_call(out.data(), [&](float* whole, int extent) {
      run_kernel(d.in.data(), d.weights.data(), d.bias.data(), whole, 0, extent);
    });
    if (::testing::Test::HasFatalFailure()) return;

    std::vector<double> ref, magnitude;
    reference::conv2d(in_c_, h_, w_, d.in.data(), out_c_, kernel_, stride_, d.weights.data(), d.bias.data(), ref,
                      magnitude);
    ASSERT_TRUE(out.guards_intact()) << "kernel wrote outside its output; " << params();
    // Float accumulation of K terms errs by at most ~K * eps * sum |terms|; random signs make it
    // far smaller, but a missing or doubled tap is ~|term| and stays far above this.
    const double scale = 2.0 * FLT_EPSILON * std::sqrt(reduction());
    check_outputs(
        out.data(), [&](size_t i) { return reference::clamp(ref[i], out_min_, out_max_); },
        [&](size_t i) { return scale * magnitude[i]; });
  }
};

}  // namespace xfeat::kernels::testing
