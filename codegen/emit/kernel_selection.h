// Which kernel runs each op, for the target ISA: the one place that chooses (STYLE.md, XNNPACK's
// gemm-config.c). The emitter asks for the function name of every op; the weight packer asks for
// the layout of every weighted layer, so the packed weights and the kernel reading them cannot
// disagree.
//
// Rule (ncnn's fallback): an op with a variant for the ISA (NEON on `neon`, AVX-512 on `avx512`) runs
// it; an op without one runs its generic kernel on any ISA. The choice depends only on the op kind and the ISA, never on the
// frame size, so one packed weight array serves every graph of a build (sparse and dense).
//
//   op               generic                        neon                             avx512
//   conv3x3s1p1      f32_conv3x3s1p1__generic       f32_conv3x3s1p1__neon_8x12       f32_conv3x3s1p1__avx512f_8x32
//   conv3x3s2p1      f32_conv3x3s2p1__generic       f32_conv3x3s2p1__neon_8x12       f32_conv3x3s2p1__avx512f_8x32
//   conv1x1          f32_conv1x1__generic           f32_conv1x1__neon_8x12           f32_conv1x1__avx512f_8x32
//   softmax_heatmap8 f32_softmax_heatmap8__generic  f32_softmax_heatmap8__neon_rr2_p5_x4  (generic)
//   resize_bilinear  f32_resize_bilinear__generic   f32_resize_bilinear__neon_x4     (generic)
//   resize_bilinear_scaled  ..._scaled__generic     f32_resize_bilinear_scaled__neon_x4  (generic)
//   linear           f32_linear__generic            f32_linear__neon_8x8             (generic)
//   other ops        f32_<op>__generic              (generic)                        (generic)
// Weight layouts: the generic convolutions read OIHW, the generic linear kTransposed; every
// SIMD convolution and the NEON linear read kOutputBlocked8.
#pragma once

#include <string>

#include "codegen/graph/graph.h"
#include "codegen/model/xfeat_architecture.h"
#include "runtime/kernels/weight_layout.h"

namespace xfeat::codegen {

enum class Isa {
  kGeneric,  // portable C++: the specification kernels only
  kNeon,     // aarch64 AdvSIMD (ARMv8.0: Cortex-A53): runtime/kernels/arm/
  kAvx512,   // x86-64 AVX-512F: runtime/kernels/x86/, for development and test hosts
};

// "generic" / "neon" / "avx512" (the --isa values); parse_isa throws CodegenError on anything else.
const char* isa_name(Isa isa);
Isa parse_isa(const std::string& name);

struct KernelChoice {
  std::string function;         // in namespace xfeat::kernels, e.g. "f32_conv1x1__neon_8x12"
  kernels::WeightLayout layout;  // of the weights and bias it reads (kOihw for weightless ops)
};

KernelChoice select_kernel(OpKind kind, Isa isa);

// The op a backbone conv layer becomes (kConv1x1, kConv3x3s1 or kConv3x3s2), as the graph
// builders map it; throws CodegenError for non-conv layers.
OpKind conv_op_kind(const LayerSpec& layer);

// A layout as generated code spells it: "kernels::WeightLayout::kOutputBlocked8".
std::string weight_layout_cpp(kernels::WeightLayout layout);

// #include lines the generated graph needs for the kernels select_kernel names on `isa`.
std::string kernel_includes(Isa isa);

}  // namespace xfeat::codegen
