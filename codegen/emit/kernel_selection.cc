#include "codegen/emit/kernel_selection.h"

#include "codegen/codegen_error.h"

namespace xfeat::codegen {

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::kGeneric: return "generic";
    case Isa::kNeon: return "neon";
    case Isa::kAvx512: return "avx512";
  }
  return "generic";
}

Isa parse_isa(const std::string& name) {
  if (name == "generic") return Isa::kGeneric;
  if (name == "neon") return Isa::kNeon;
  if (name == "avx512") return Isa::kAvx512;
  throw CodegenError("unknown ISA '" + name + "' (expected generic, neon or avx512)");
}

KernelChoice select_kernel(OpKind kind, Isa isa) {
  using kernels::WeightLayout;
  if (isa == Isa::kNeon) {
    switch (kind) {
      case OpKind::kConv3x3s1: return {"f32_conv3x3s1p1__neon_8x12", WeightLayout::kOutputBlocked8};
      case OpKind::kConv3x3s2: return {"f32_conv3x3s2p1__neon_8x12", WeightLayout::kOutputBlocked8};
      case OpKind::kConv1x1: return {"f32_conv1x1__neon_8x12", WeightLayout::kOutputBlocked8};
      case OpKind::kSoftmaxHeatmap8: return {"f32_softmax_heatmap8__neon_rr2_p5_x4", WeightLayout::kOihw};
      case OpKind::kResizeBilinear: return {"f32_resize_bilinear__neon_x4", WeightLayout::kOihw};
      case OpKind::kResizeBilinearScaled: return {"f32_resize_bilinear_scaled__neon_x4", WeightLayout::kOihw};
      case OpKind::kLinear: return {"f32_linear__neon_8x8", WeightLayout::kOutputBlocked8};
      default: break;  // no NEON variant: the generic kernel runs
    }
  }
  if (isa == Isa::kAvx512) {
    switch (kind) {
      case OpKind::kConv3x3s1: return {"f32_conv3x3s1p1__avx512f_8x32", WeightLayout::kOutputBlocked8};
      case OpKind::kConv3x3s2: return {"f32_conv3x3s2p1__avx512f_8x32", WeightLayout::kOutputBlocked8};
      case OpKind::kConv1x1: return {"f32_conv1x1__avx512f_8x32", WeightLayout::kOutputBlocked8};
      default: break;  // no AVX-512 variant: the generic kernel runs
    }
  }
  if (kind == OpKind::kLinear) return {"f32_linear__generic", WeightLayout::kTransposed};
  // Generic kernels are named after the op: f32_<op>__generic (u8_to_f32 converts from uint8).
  const std::string op = op_name(kind);
  return {(kind == OpKind::kU8ToF32 ? "" : "f32_") + op + "__generic", WeightLayout::kOihw};
}

OpKind conv_op_kind(const LayerSpec& layer) {
  if (layer.kernel == 1 && layer.stride == 1) return OpKind::kConv1x1;
  if (layer.kernel == 3 && layer.stride == 1) return OpKind::kConv3x3s1;
  if (layer.kernel == 3 && layer.stride == 2) return OpKind::kConv3x3s2;
  throw CodegenError("layer " + layer.name + " is not a 1x1 or 3x3 convolution");
}

std::string weight_layout_cpp(kernels::WeightLayout layout) {
  switch (layout) {
    case kernels::WeightLayout::kOihw: return "kernels::WeightLayout::kOihw";
    case kernels::WeightLayout::kOutputBlocked8: return "kernels::WeightLayout::kOutputBlocked8";
    case kernels::WeightLayout::kTransposed: return "kernels::WeightLayout::kTransposed";
  }
  throw CodegenError("unknown weight layout");
}

std::string kernel_includes(Isa isa) {
  std::string s = "#include \"runtime/kernels/generic/kernels.h\"\n";
  if (isa == Isa::kNeon) s += "#include \"runtime/kernels/arm/kernels_neon.h\"\n";
  if (isa == Isa::kAvx512) s += "#include \"runtime/kernels/x86/kernels_avx512.h\"\n";
  return s;
}

}  // namespace xfeat::codegen
