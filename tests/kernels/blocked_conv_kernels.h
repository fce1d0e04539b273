// The SIMD convolution kernels of this target that read WeightLayout::kOutputBlocked8, as sets the
// blocked-conv tests run one by one: NEON on aarch64, AVX-512F on x86-64 (only on a CPU that
// has it). Other targets have none.
#pragma once

#include <vector>

#include "tests/kernels/conv_tester.h"  // Conv3x3Fn, Conv1x1Fn

#if defined(__aarch64__)
#include "runtime/kernels/arm/kernels_neon.h"
#elif defined(__x86_64__)
#include "runtime/kernels/isa_support.h"
#include "runtime/kernels/x86/kernels_avx512.h"
#endif

namespace xfeat::kernels::testing {

struct BlockedConvKernels {
  struct Kernel {
    const char* name;
    Conv3x3Fn spatial;    // the 3x3 kernels
    Conv1x1Fn pointwise;  // the 1x1 kernel
  };
  const char* isa;
  Kernel conv1x1, conv3x3s1, conv3x3s2;
};

// The sets this build has and this CPU runs.
inline std::vector<BlockedConvKernels> blocked_conv_kernel_sets() {
  std::vector<BlockedConvKernels> sets;
#if defined(__aarch64__)
  sets.push_back({"neon",
                  {"f32_conv1x1__neon_8x12", nullptr, f32_conv1x1__neon_8x12},
                  {"f32_conv3x3s1p1__neon_8x12", f32_conv3x3s1p1__neon_8x12, nullptr},
                  {"f32_conv3x3s2p1__neon_8x12", f32_conv3x3s2p1__neon_8x12, nullptr}});
#elif defined(__x86_64__)
  if (cpu_runs_isa("avx512")) {
    sets.push_back({"avx512",
                    {"f32_conv1x1__avx512f_8x32", nullptr, f32_conv1x1__avx512f_8x32},
                    {"f32_conv3x3s1p1__avx512f_8x32", f32_conv3x3s1p1__avx512f_8x32, nullptr},
                    {"f32_conv3x3s2p1__avx512f_8x32", f32_conv3x3s2p1__avx512f_8x32, nullptr}});
  }
#endif
  return sets;
}

}  // namespace xfeat::kernels::testing
