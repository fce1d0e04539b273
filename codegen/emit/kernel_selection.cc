#include "codegen/emit/kernel_selection.h"

#include "codegen/codegen_error.h"
#include "codegen/emit/op_split.h"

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

const KernelConfig& select_kernel(const Graph& g, const Op& op, Isa isa) {
  LayerChannels layer;
  if (!op.layer.empty()) {  // a weighted layer: its channels decide, as for the weight packer
    layer.in_c = op.inputs[0] == kFrameInput ? 1 : g.buffers[op.inputs[0]].c;
    layer.out_c = g.buffers[op.output].c;
  }
  return kernel_config(op.kind, isa, layer);
}

const KernelConfig& select_kernel(OpKind kind, Isa isa, const LayerChannels& layer) {
  return kernel_config(kind, isa, layer);
}

void add_kernel_scratch(Graph* g, Isa isa) {
  for (size_t i = 0; i < g->ops.size(); ++i) {
    Op& op = g->ops[i];
    const KernelConfig& kernel = select_kernel(*g, op, isa);
    if (!kernel.scratch_floats) continue;
    const LayerChannels layer{g->buffers[op.inputs[0]].c, g->buffers[op.output].c};
    const OpSplit split = choose_split(*g, op, kernel);
    const int slots = split.split() ? (split.n + split.grain - 1) / split.grain : 1;
    Buffer b;
    b.name = (op.layer.empty() ? g->buffers[op.output].name : op.layer) + ".scratch";
    b.c = slots;
    b.h = 1;
    b.w = static_cast<int>(kernel.scratch_floats(layer));
    b.first_op = b.last_op = static_cast<int>(i);
    op.scratch = static_cast<int>(g->buffers.size());
    g->buffers.push_back(b);
  }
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
    case kernels::WeightLayout::kWinograd4x4Blocked8: return "kernels::WeightLayout::kWinograd4x4Blocked8";
  }
  throw CodegenError("unknown weight layout");
}

std::string kernel_includes(Isa isa) {
  std::string s;
  auto include = [&](const std::string& header) {
    const std::string line = "#include \"" + header + "\"\n";
    if (s.find(line) == std::string::npos) s += line;
  };
  include("runtime/kernels/generic/kernels.h");
  for (size_t i = 0; i < kKernelConfigCount; ++i)
    if (kKernelConfigs[i].isa == isa) include(kKernelConfigs[i].header);
  return s;
}

}  // namespace xfeat::codegen
