// Tester for the SIMD convolution kernels that read WeightLayout::kOutputBlocked8 (NEON on
// aarch64, AVX-512 on x86-64; blocked_conv_kernels.h lists them): runs the generic kernel (the
// specification) on OIHW weights and the SIMD kernel on the same weights packed as the codegen
// packs them (weight_layout.h), then compares every output:
//
//   |simd - generic| <= 4 * FLT_EPSILON * sqrt(K) * (|bias| + sum |w * x|),  K = in_c * k * k + 1
//
// (kernels_neon.h, kernels_avx512.h). The magnitude term is the generic kernel run on |in|, |w|,
// |bias|, so the check is cheap enough for XFeat's full layer shapes. Inputs carry NaN guards (a
// read outside the tensor poisons results), outputs value guards (a write outside is caught). A
// failure prints every parameter. Parameters, inputs and the output check: ConvTestParams
// (conv_tester.h).
//   BlockedConvTester(kernels).kernel_size(3).stride(2).in_c(13).out_c(9).h(7).w(29).relu().Test();
#pragma once

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "runtime/kernels/generic/kernels.h"
#include "runtime/kernels/weight_layout.h"
#include "tests/kernels/blocked_conv_kernels.h"
#include "tests/kernels/conv_tester.h"
#include "tests/kernels/kernel_test_data.h"

namespace xfeat::kernels::testing {

class BlockedConvTester : public ConvTestParams<BlockedConvTester> {
 public:
  explicit BlockedConvTester(const BlockedConvKernels& kernels) : kernels_(kernels) {}

  BlockedConvTester& label(std::string l) { label_ = std::move(l); return *this; }

  const BlockedConvKernels::Kernel& kernel() const {
    if (kernel_ == 1) return kernels_.conv1x1;
    return stride_ == 1 ? kernels_.conv3x3s1 : kernels_.conv3x3s2;
  }

  std::string params() const { return label_ + (label_.empty() ? "" : " ") + kernel().name + ": " + shape(); }

  void Test() const {
    ASSERT_TRUE(kernel_ == 1 || kernel_ == 3) << params();
    ASSERT_TRUE(kernel_ == 3 || stride_ == 1) << params();
    const Inputs d = make_inputs();

    constexpr WeightLayout kLayout = WeightLayout::kOutputBlocked8;
    const int taps = kernel_ * kernel_;
    GuardedBuffer packed_w(packed_weight_floats(kLayout, out_c_, in_c_, taps));
    GuardedBuffer packed_b(packed_bias_floats(kLayout, out_c_));
    pack_conv_weights(kLayout, out_c_, in_c_, taps, d.weights.data(), d.bias.data(), packed_w.data(),
                      packed_b.data());

    GuardedBuffer expected(out_size(), kOutputGuard);
    GuardedBuffer got(out_size(), kOutputGuard);
    run_generic(d.in.data(), d.weights.data(), d.bias.data(), expected.data(), out_min_, out_max_);
    call_in_ranges([&](int begin, int end) {
      run_simd(d.in.data(), packed_w.data(), packed_b.data(), got.data(), begin, end);
    });
    ASSERT_TRUE(got.guards_intact()) << kernel().name << " wrote outside its output; " << params();
    expect_same_as_one_call(got.data(), [&](float* whole, int extent) {
      run_simd(d.in.data(), packed_w.data(), packed_b.data(), whole, 0, extent);
    });
    if (::testing::Test::HasFatalFailure()) return;

    // Error scale: the generic kernel on magnitudes, unclamped.
    const GuardedBuffer abs_in = absolute_values(d.in.data(), d.in.size());
    const GuardedBuffer abs_w = absolute_values(d.weights.data(), d.weights.size());
    const GuardedBuffer abs_b = absolute_values(d.bias.data(), d.bias.size());
    GuardedBuffer magnitude(out_size(), kOutputGuard);
    run_generic(abs_in.data(), abs_w.data(), abs_b.data(), magnitude.data(), -INFINITY, INFINITY);

    const double scale = 4.0 * FLT_EPSILON * std::sqrt(reduction());
    check_outputs(
        got.data(), [&](size_t i) { return expected[i]; }, [&](size_t i) { return scale * magnitude[i]; });
  }

 private:
  // The generic kernels (the specification), and the set's SIMD ones with the tester's clamp.
  void run_generic(const float* in, const float* wt, const float* b, float* out, float lo, float hi) const {
    if (kernel_ == 1) {
      f32_conv1x1__generic(in_c_, h_ * w_, in, out_c_, wt, b, out, lo, hi, 0, h_ * w_);
    } else {
      (stride_ == 1 ? f32_conv3x3s1p1__generic : f32_conv3x3s2p1__generic)(in_c_, h_, w_, in, out_c_, wt, b, out, lo,
                                                                             hi, 0, out_h());
    }
  }
  // The SIMD kernel on rows (3x3) or pixels (1x1) [begin, end).
  void run_simd(const float* in, const float* wt, const float* b, float* out, int begin, int end) const {
    if (kernel_ == 1) {
      kernel().pointwise(in_c_, h_ * w_, in, out_c_, wt, b, out, out_min_, out_max_, begin, end);
    } else {
      kernel().spatial(in_c_, h_, w_, in, out_c_, wt, b, out, out_min_, out_max_, begin, end);
    }
  }

  const BlockedConvKernels& kernels_;
  std::string label_;
};

}  // namespace xfeat::kernels::testing
