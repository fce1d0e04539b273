// Which kernel runs each op, for the target ISA: the generator's view of the kernel configuration
// table (codegen/configs/kernel_config.h, the one place that chooses). The emitter asks for the
// kernel of every op; the weight packer asks for the layout of every weighted layer, by the same
// layer channels, so the packed weights and the kernel reading them cannot disagree.
#pragma once

#include <string>

#include "codegen/configs/kernel_config.h"
#include "codegen/graph/graph.h"
#include "codegen/model/xfeat_architecture.h"
#include "runtime/kernels/weight_layout.h"

namespace xfeat::codegen {

// "generic" / "neon" / "avx512" (the --isa values); parse_isa throws CodegenError on anything else.
const char* isa_name(Isa isa);
Isa parse_isa(const std::string& name);

// The table row for an op of a graph (its layer channels from the op's input and output buffers)
// or for a kind and layer; both name the same row for the same layer.
const KernelConfig& select_kernel(const Graph& g, const Op& op, Isa isa);
const KernelConfig& select_kernel(OpKind kind, Isa isa, const LayerChannels& layer = {});

// Adds, for every op whose kernel on `isa` needs scratch (KernelConfig::scratch_floats), one buffer
// live during that op only, one slot per range of its split, and sets Op::scratch: call before
// planning the arena, with the ISA the graph is emitted for.
void add_kernel_scratch(Graph* g, Isa isa);

// The op a backbone conv layer becomes (kConv1x1, kConv3x3s1 or kConv3x3s2), as the graph
// builders map it; throws CodegenError for non-conv layers.
OpKind conv_op_kind(const LayerSpec& layer);

// A layout as generated code spells it: "kernels::WeightLayout::kOutputBlocked8".
std::string weight_layout_cpp(kernels::WeightLayout layout);

// #include lines the generated graph needs for the kernels of `isa`: the generic header and the
// header of every table row of `isa`.
std::string kernel_includes(Isa isa);

}  // namespace xfeat::codegen
