// This target's SIMD kernels of the generic ops that both ISAs have, for the *_simd_test.cc files
// that test them against the generic kernels: NEON on aarch64, AVX-512F on x86-64 (skipped on a
// CPU without it). The convolutions' sets are blocked_conv_kernels.h.
#pragma once

#if defined(__aarch64__)
#include "runtime/kernels/arm/kernels_neon.h"
#elif defined(__x86_64__)
#include "runtime/kernels/isa_support.h"
#include "runtime/kernels/x86/kernels_avx512.h"
#endif

namespace xfeat::kernels::testing {

#if defined(__aarch64__)
struct SimdOpKernels {
  static constexpr const char* kIsa = "neon";
  static constexpr auto softmax_heatmap8 = &f32_softmax_heatmap8__neon_rr2_p5_x4;
  static constexpr auto space_to_depth8 = &f32_space_to_depth8__neon_x4;
  static constexpr auto instance_norm_partials = &f32_instance_norm_partials__neon_x16;
  static constexpr auto instance_norm_apply = &f32_instance_norm_apply__neon_x16;
  static constexpr auto instance_norm = &f32_instance_norm__neon_x16;
  static bool available() { return true; }
};
#elif defined(__x86_64__)
struct SimdOpKernels {
  static constexpr const char* kIsa = "avx512";
  static constexpr auto softmax_heatmap8 = &f32_softmax_heatmap8__avx512f_rr2_p5_scalef_x16;
  static constexpr auto space_to_depth8 = &f32_space_to_depth8__avx512f_x16;
  static constexpr auto instance_norm_partials = &f32_instance_norm_partials__avx512f_x32;
  static constexpr auto instance_norm_apply = &f32_instance_norm_apply__avx512f_x32;
  static constexpr auto instance_norm = &f32_instance_norm__avx512f_x32;
  static bool available() { return cpu_runs_isa("avx512"); }
};
#endif

}  // namespace xfeat::kernels::testing
