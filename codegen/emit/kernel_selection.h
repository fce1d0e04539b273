// Which kernel runs each op, for the target ISA: the one place that chooses (STYLE.md, XNNPACK's
// gemm-config.c). The emitter asks for the function name of every op; the weight packer asks for
// the layout of every weighted layer, so the packed weights and the kernel reading them cannot
// disagree.
//
// Rule (ncnn's fallback): an op with a NEON variant runs it on `neon`; an op without one runs its
// generic kernel on either ISA. The choice depends only on the op kind and the ISA, never on the
// frame size, so one packed weight array serves every graph of a build (sparse and dense).
//
//   op              generic                            neon
//   conv3x3s1p1     f32_conv3x3s1p1__generic (OIHW)     f32_conv3x3s1p1__neon_8x12 (kOutputBlocked8)
//   conv3x3s2p1     f32_conv3x3s2p1__generic (OIHW)     f32_conv3x3s2p1__neon_8x12 (kOutputBlocked8)
//   conv1x1         f32_conv1x1__generic (OIHW)         f32_conv1x1__neon_8x12 (kOutputBlocked8)
//   softmax_heatmap8 f32_softmax_heatmap8__generic      f32_softmax_heatmap8__neon_rr2_p5_x4
//   linear          f32_linear__generic (kTransposed)   f32_linear__neon_8x8 (kOutputBlocked8)
//   other ops       f32_<op>__generic                  (generic)
#pragma once

#include <string>

#include "codegen/graph/graph.h"
#include "codegen/model/xfeat_architecture.h"
#include "runtime/kernels/weight_layout.h"

namespace xfeat::codegen {

enum class Isa {
  kGeneric,  // portable C++: the specification kernels only
  kNeon,     // aarch64 AdvSIMD (ARMv8.0: Cortex-A53): runtime/kernels/arm/
};

// "generic" / "neon" (the --isa values); parse_isa throws CodegenError on anything else.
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
