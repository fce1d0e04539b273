// Kernel selection (the kernel configuration table, codegen/configs/kernel_config.h, through
// codegen/emit/kernel_selection.h) and the packing that follows it: the table's own invariants, every op on
// every ISA (NEON variants where they exist, the generic kernel otherwise), the weight layout of
// every backbone and fine_matcher layer, the packed values against weight_layout.h's formula, and
// the generated graph and fine_matcher naming the selected kernels and including the NEON header
// only for neon.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <string>
#include <vector>

#include "codegen/codegen_error.h"
#include "codegen/configs/kernel_config.h"
#include "codegen/emit/cpp_emitter.h"
#include "codegen/emit/fine_matcher_emitter.h"
#include "codegen/emit/kernel_selection.h"
#include "codegen/emit/op_split.h"
#include "codegen/emit/weight_packer.h"
#include "codegen/graph/graph.h"
#include "codegen/model/folded_model.h"
#include "codegen/planner/plan_graph.h"
#include "runtime/kernels/winograd_f4x4_3x3.h"
#include "runtime/kernels/x86/kernels_avx512.h"

namespace xfeat::codegen {
namespace {

using kernels::WeightLayout;

constexpr OpKind kAllKinds[] = {OpKind::kU8ToF32,        OpKind::kResizeBilinear, OpKind::kResizeBilinearScaled,
                                OpKind::kInstanceNorm,   OpKind::kConv3x3s1,      OpKind::kConv3x3s2,
                                OpKind::kConv1x1,        OpKind::kAvgPool4,       OpKind::kAdd,
                                OpKind::kSigmoid,        OpKind::kSpaceToDepth8,  OpKind::kSoftmaxHeatmap8,
                                OpKind::kL2NormChannels, OpKind::kLinear};

std::string generic_name(OpKind kind) {
  return (kind == OpKind::kU8ToF32 ? "" : "f32_") + std::string(op_name(kind)) + "__generic";
}

// Every op has a name and a generic row; every row's split grain keeps ranges on the weight
// layout's blocks, and its header is the one of its ISA.
TEST(KernelConfigTable, EveryOpHasANameAndAGenericRow) {
  ASSERT_EQ(kOpConfigCount, std::size(kAllKinds));
  for (OpKind kind : kAllKinds) {
    EXPECT_STRNE(op_name(kind), "?");
    bool generic = false;
    for (size_t i = 0; i < kKernelConfigCount; ++i)
      generic |= kKernelConfigs[i].op == kind && kKernelConfigs[i].isa == Isa::kGeneric && !kKernelConfigs[i].serves;
    EXPECT_TRUE(generic) << op_name(kind) << " has no generic row serving every layer";
  }
}

TEST(KernelConfigTable, RowsAreConsistent) {
  for (size_t i = 0; i < kKernelConfigCount; ++i) {
    const KernelConfig& c = kKernelConfigs[i];
    SCOPED_TRACE(c.function);
    EXPECT_GT(c.grain, 0);
    if (c.split == SplitRule::kOutChannels || c.split == SplitRule::kOutChannelsOrRows) {
      EXPECT_EQ(c.grain % kernels::weight_layout_block(c.layout), 0);
    }
    const std::string fn = c.function, suffix = std::string("__") + (c.isa == Isa::kAvx512 ? "avx512f" : isa_name(c.isa));
    EXPECT_NE(fn.find(suffix), std::string::npos) << "the name carries the ISA";
    EXPECT_NE(fn.find(op_name(c.op)), std::string::npos) << "the name carries the op";
    EXPECT_NE(kernel_includes(c.isa).find(c.header), std::string::npos);
  }
}

TEST(KernelSelection, GenericIsaRunsTheSpecificationKernels) {
  for (OpKind kind : kAllKinds) {
    const KernelConfig& c = select_kernel(kind, Isa::kGeneric);
    EXPECT_EQ(c.function, generic_name(kind)) << op_name(kind);
    // f32_linear__generic reads the Linear weight transposed; every other kernel reads OIHW.
    EXPECT_EQ(c.layout, kind == OpKind::kLinear ? WeightLayout::kTransposed : WeightLayout::kOihw) << op_name(kind);
  }
}

TEST(KernelSelection, NeonVariantsOrTheGenericFallback) {
  EXPECT_STREQ(select_kernel(OpKind::kConv3x3s1, Isa::kNeon).function, "f32_conv3x3s1p1__neon_8x12");
  EXPECT_STREQ(select_kernel(OpKind::kConv3x3s2, Isa::kNeon).function, "f32_conv3x3s2p1__neon_8x12");
  EXPECT_STREQ(select_kernel(OpKind::kConv1x1, Isa::kNeon).function, "f32_conv1x1__neon_8x12");
  EXPECT_STREQ(select_kernel(OpKind::kSoftmaxHeatmap8, Isa::kNeon).function, "f32_softmax_heatmap8__neon_rr2_p5_x4");
  EXPECT_STREQ(select_kernel(OpKind::kResizeBilinear, Isa::kNeon).function, "f32_resize_bilinear__neon_x4");
  EXPECT_STREQ(select_kernel(OpKind::kResizeBilinearScaled, Isa::kNeon).function, "f32_resize_bilinear_scaled__neon_x4");
  EXPECT_STREQ(select_kernel(OpKind::kLinear, Isa::kNeon).function, "f32_linear__neon_8x8");
  EXPECT_STREQ(select_kernel(OpKind::kInstanceNorm, Isa::kNeon).function, "f32_instance_norm__neon_x16");
  EXPECT_STREQ(select_kernel(OpKind::kAdd, Isa::kNeon).function, "f32_add__neon_x16");
  EXPECT_STREQ(select_kernel(OpKind::kSpaceToDepth8, Isa::kNeon).function, "f32_space_to_depth8__neon_x4");
  EXPECT_STREQ(select_kernel(OpKind::kL2NormChannels, Isa::kNeon).function, "f32_l2norm_channels__neon_x16");
  for (OpKind kind : {OpKind::kConv3x3s1, OpKind::kConv3x3s2, OpKind::kConv1x1, OpKind::kLinear})
    EXPECT_EQ(select_kernel(kind, Isa::kNeon).layout, WeightLayout::kOutputBlocked8) << op_name(kind);
  for (OpKind kind : {OpKind::kResizeBilinear, OpKind::kResizeBilinearScaled, OpKind::kInstanceNorm, OpKind::kAdd,
                      OpKind::kSpaceToDepth8, OpKind::kL2NormChannels})
    EXPECT_EQ(select_kernel(kind, Isa::kNeon).layout, WeightLayout::kOihw) << op_name(kind);
  for (OpKind kind : {OpKind::kU8ToF32, OpKind::kAvgPool4, OpKind::kSigmoid}) {
    EXPECT_EQ(select_kernel(kind, Isa::kNeon).function, generic_name(kind)) << op_name(kind);
    EXPECT_EQ(select_kernel(kind, Isa::kNeon).layout, WeightLayout::kOihw) << op_name(kind);
  }
}

TEST(KernelSelection, Avx512VariantsOrTheGenericFallback) {
  EXPECT_STREQ(select_kernel(OpKind::kConv3x3s1, Isa::kAvx512).function, "f32_conv3x3s1p1__avx512f_8x32");
  EXPECT_STREQ(select_kernel(OpKind::kConv3x3s2, Isa::kAvx512).function, "f32_conv3x3s2p1__avx512f_8x32");
  EXPECT_STREQ(select_kernel(OpKind::kConv1x1, Isa::kAvx512).function, "f32_conv1x1__avx512f_8x32");
  EXPECT_STREQ(select_kernel(OpKind::kConv3x3s1, Isa::kAvx512, {24, 24}).function,
               "f32_conv3x3s1p1_wino4x4__avx512f_16x16");
  EXPECT_EQ(select_kernel(OpKind::kConv3x3s1, Isa::kAvx512, {24, 24}).layout, WeightLayout::kWinograd4x4Blocked8);
  EXPECT_STREQ(select_kernel(OpKind::kSoftmaxHeatmap8, Isa::kAvx512).function,
               "f32_softmax_heatmap8__avx512f_rr2_p5_scalef_x16");
  for (OpKind kind : {OpKind::kConv3x3s1, OpKind::kConv3x3s2, OpKind::kConv1x1})
    EXPECT_EQ(select_kernel(kind, Isa::kAvx512).layout, WeightLayout::kOutputBlocked8) << op_name(kind);
  EXPECT_STREQ(select_kernel(OpKind::kResizeBilinear, Isa::kAvx512).function, "f32_resize_bilinear__avx512f_x16");
  EXPECT_STREQ(select_kernel(OpKind::kInstanceNorm, Isa::kAvx512).function, "f32_instance_norm__avx512f_x32");
  EXPECT_STREQ(select_kernel(OpKind::kSpaceToDepth8, Isa::kAvx512).function, "f32_space_to_depth8__avx512f_x16");
  const OpKind avx512_ops[] = {OpKind::kConv3x3s1, OpKind::kConv3x3s2, OpKind::kConv1x1, OpKind::kSoftmaxHeatmap8,
                               OpKind::kResizeBilinear, OpKind::kInstanceNorm, OpKind::kSpaceToDepth8};
  for (OpKind kind : kAllKinds) {
    if (std::find(std::begin(avx512_ops), std::end(avx512_ops), kind) != std::end(avx512_ops)) continue;
    EXPECT_EQ(select_kernel(kind, Isa::kAvx512).function, generic_name(kind)) << op_name(kind);
  }
}

TEST(KernelSelection, IsaNames) {
  EXPECT_EQ(parse_isa("generic"), Isa::kGeneric);
  EXPECT_EQ(parse_isa("neon"), Isa::kNeon);
  EXPECT_STREQ(isa_name(Isa::kNeon), "neon");
  EXPECT_STREQ(isa_name(Isa::kGeneric), "generic");
  EXPECT_EQ(parse_isa("avx512"), Isa::kAvx512);
  EXPECT_STREQ(isa_name(Isa::kAvx512), "avx512");
  EXPECT_THROW(parse_isa("sse"), CodegenError);
  EXPECT_THROW(parse_isa("NEON"), CodegenError);
}

// Weights with distinct values: weight i of a layer is i + 1, bias o is -(o + 1).
FoldedLayer numbered_layer(const LayerSpec& spec) {
  FoldedLayer l;
  l.spec = spec;
  size_t size = 1;
  for (int64_t d : weight_shape(spec)) size *= static_cast<size_t>(d);
  l.weight.resize(size);
  for (size_t i = 0; i < l.weight.size(); ++i) l.weight[i] = static_cast<float>(i + 1);
  for (int o = 0; o < spec.out_c; ++o) l.bias.push_back(static_cast<float>(-(o + 1)));
  return l;
}

FoldedModel numbered_model() {
  FoldedModel m;
  for (const LayerSpec& spec : backbone_layers()) m.backbone.push_back(numbered_layer(spec));
  for (const LayerSpec& spec : fine_matcher_layers()) m.fine_matcher.push_back(numbered_layer(spec));
  return m;
}

PackedWeights pack_all(const FoldedModel& model, Isa isa) {
  PackedWeights packed = pack_backbone(model, isa);
  pack_fine_matcher(model, &packed);
  return packed;
}

TEST(KernelSelection, PackedWeightsFollowTheSelectedLayout) {
  const FoldedModel model = numbered_model();
  const PackedWeights generic = pack_backbone(model, Isa::kGeneric);
  const PackedWeights neon = pack_backbone(model, Isa::kNeon);
  EXPECT_EQ(generic.isa, Isa::kGeneric);
  EXPECT_EQ(neon.isa, Isa::kNeon);
  for (const FoldedLayer& layer : model.backbone) {
    const LayerSpec& s = layer.spec;
    const int taps = s.kernel * s.kernel;
    SCOPED_TRACE(s.name);
    const auto& g = generic.layers.at(s.name);
    for (size_t i = 0; i < layer.weight.size(); ++i) ASSERT_EQ(generic.data[g.weight_offset + i], layer.weight[i]);
    for (int o = 0; o < s.out_c; ++o) ASSERT_EQ(generic.data[g.bias_offset + o], layer.bias[o]);
    // neon: [ceil(out_c / 8)][in_c][taps][8], zeros past out_c, bias padded to a multiple of 8;
    // the Winograd layers: [ceil(out_c / 8)][36][in_c][8] of G g G^T.
    const auto& n = neon.layers.at(s.name);
    const int padded = (s.out_c + 7) / 8 * 8;
    const bool winograd = conv_op_kind(s) == OpKind::kConv3x3s1 && s.in_c >= 16 && s.out_c >= 16;
    EXPECT_EQ(select_kernel(conv_op_kind(s), Isa::kNeon, {s.in_c, s.out_c}).layout,
              winograd ? WeightLayout::kWinograd4x4Blocked8 : WeightLayout::kOutputBlocked8);
    for (int oc = 0; oc < padded; ++oc) {
      ASSERT_EQ(neon.data[n.bias_offset + oc], oc < s.out_c ? layer.bias[oc] : 0.0f) << "bias " << oc;
      if (winograd) {
        for (int ic = 0; ic < s.in_c; ++ic) {
          float u[36] = {};
          if (oc < s.out_c) kernels::winograd::transform_kernel(&layer.weight[(static_cast<size_t>(oc) * s.in_c + ic) * 9], u);
          for (int p = 0; p < 36; ++p)
            ASSERT_EQ(neon.data[n.weight_offset + ((static_cast<size_t>(oc / 8) * 36 + p) * s.in_c + ic) * 8 + oc % 8], u[p])
                << "oc " << oc << " ic " << ic << " position " << p;
        }
        continue;
      }
      for (int ic = 0; ic < s.in_c; ++ic) {
        for (int t = 0; t < taps; ++t) {
          const size_t packed = ((static_cast<size_t>(oc / 8) * s.in_c + ic) * taps + t) * 8 + oc % 8;
          const float expected = oc < s.out_c ? layer.weight[(static_cast<size_t>(oc) * s.in_c + ic) * taps + t] : 0.0f;
          ASSERT_EQ(neon.data[n.weight_offset + packed], expected) << "oc " << oc << " ic " << ic << " tap " << t;
        }
      }
    }
    EXPECT_EQ(n.weight_offset % 16, 0u);  // 64-byte aligned, as the packer promises
  }
}

PlannedGraph planned_graph(Isa isa) {
  PlannedGraph planned;
  planned.graph = build_xfeat_graph(480, 360);
  add_kernel_scratch(&planned.graph, isa);
  planned.arena_bytes = plan_graph_arena(&planned.graph, kArenaAlignment);
  return planned;
}

// The Winograd row serves XFeat's 3x3 stride-1 layers of 16 channels and more (block2 to
// block_fusion), with arena scratch in one slot per range of its split; block1's stay direct.
TEST(KernelSelection, WinogradServesTheWideStride1Layers) {
  EXPECT_STREQ(select_kernel(OpKind::kConv3x3s1, Isa::kNeon, {24, 24}).function, "f32_conv3x3s1p1_wino4x4__neon_8x12");
  EXPECT_STREQ(select_kernel(OpKind::kConv3x3s1, Isa::kNeon, {8, 8}).function, "f32_conv3x3s1p1__neon_8x12");
  EXPECT_STREQ(select_kernel(OpKind::kConv3x3s1, Isa::kGeneric, {64, 64}).function, "f32_conv3x3s1p1__generic");
  const PlannedGraph neon = planned_graph(Isa::kNeon);
  std::vector<std::string> winograd;
  for (const Op& op : neon.graph.ops) {
    const KernelConfig& k = select_kernel(neon.graph, op, Isa::kNeon);
    if (k.layout != WeightLayout::kWinograd4x4Blocked8) {
      EXPECT_EQ(op.scratch, -1) << op.layer;
      continue;
    }
    winograd.push_back(op.layer);
    ASSERT_GE(op.scratch, 0) << op.layer;
    const Buffer& scratch = neon.graph.buffers[op.scratch];
    const OpSplit split = choose_split(neon.graph, op, k);
    EXPECT_LE(scratch.c, kScratchSlots) << op.layer;
    EXPECT_EQ(scratch.c, (split.n + split.grain - 1) / split.grain) << op.layer;
    EXPECT_EQ(static_cast<size_t>(scratch.w), kernels::winograd::scratch_floats(neon.graph.buffers[op.inputs[0]].c));
    EXPECT_EQ(scratch.first_op, scratch.last_op);
  }
  EXPECT_EQ(winograd, (std::vector<std::string>{"block2.0", "block2.1", "block3.1", "block4.1", "block4.2", "block5.1",
                                                "block5.2", "block_fusion.0", "block_fusion.1"}));
  // The AVX-512 row serves the same layers, with its wider scratch (kernels_avx512.h).
  const PlannedGraph avx512 = planned_graph(Isa::kAvx512);
  std::vector<std::string> avx512_winograd;
  for (const Op& op : avx512.graph.ops) {
    if (select_kernel(avx512.graph, op, Isa::kAvx512).layout != WeightLayout::kWinograd4x4Blocked8) continue;
    avx512_winograd.push_back(op.layer);
    ASSERT_GE(op.scratch, 0) << op.layer;
    EXPECT_EQ(static_cast<size_t>(avx512.graph.buffers[op.scratch].w),
              kernels::wino4x4_avx512_scratch_floats(avx512.graph.buffers[op.inputs[0]].c));
  }
  EXPECT_EQ(avx512_winograd, winograd);
}

TEST(KernelSelection, GeneratedGraphCallsTheSelectedKernels) {
  const FoldedModel model = numbered_model();
  const std::string generic = emit_graph_cc(planned_graph(Isa::kGeneric), pack_backbone(model, Isa::kGeneric), "test");
  const std::string neon = emit_graph_cc(planned_graph(Isa::kNeon), pack_backbone(model, Isa::kNeon), "test");
  EXPECT_NE(neon.find("kernels::f32_conv3x3s1p1_wino4x4__neon_8x12("), std::string::npos);
  EXPECT_EQ(generic.find("__neon"), std::string::npos);
  EXPECT_EQ(generic.find("runtime/kernels/arm/kernels_neon.h"), std::string::npos);
  EXPECT_NE(generic.find("kernels::f32_conv3x3s1p1__generic("), std::string::npos);
  EXPECT_NE(neon.find("#include \"runtime/kernels/arm/kernels_neon.h\""), std::string::npos);
  for (const char* call : {"kernels::f32_conv3x3s1p1__neon_8x12(", "kernels::f32_conv3x3s2p1__neon_8x12(",
                           "kernels::f32_conv1x1__neon_8x12(", "kernels::f32_softmax_heatmap8__neon_rr2_p5_x4(",
                           "kernels::f32_resize_bilinear__neon_x4(", "kernels::f32_instance_norm_partials__neon_x16(",
                           "kernels::f32_instance_norm_apply__neon_x16(", "kernels::f32_add__neon_x16(",
                           "kernels::f32_space_to_depth8__neon_x4(", "kernels::f32_l2norm_channels__neon_x16("})
    EXPECT_NE(neon.find(call), std::string::npos) << call;
  for (const char* call : {"kernels::f32_conv3x3s1p1__generic(", "kernels::f32_instance_norm_partials__generic("})
    EXPECT_EQ(neon.find(call), std::string::npos) << call;
  EXPECT_NE(neon.find("kWeightsSource, \"neon\""), std::string::npos) << "the graph records its ISA";
  const std::string avx512 = emit_graph_cc(planned_graph(Isa::kAvx512), pack_backbone(model, Isa::kAvx512), "test");
  EXPECT_NE(avx512.find("#include \"runtime/kernels/x86/kernels_avx512.h\""), std::string::npos);
  EXPECT_NE(avx512.find("kernels::f32_conv1x1__avx512f_8x32("), std::string::npos);
  EXPECT_EQ(avx512.find("__neon"), std::string::npos);
}

// The fine_matcher's Linear layers in each ISA's layout: W[o][i] reads back through
// packed_linear_weight from both, and the NEON layout is the [out/8][in][8] panel the GEMM tiles read.
TEST(KernelSelection, FineMatcherWeightsFollowTheSelectedLayout) {
  const FoldedModel model = numbered_model();
  const PackedWeights generic = pack_all(model, Isa::kGeneric);
  const PackedWeights neon = pack_all(model, Isa::kNeon);
  ASSERT_EQ(model.fine_matcher.size(), 5u);
  for (const FoldedLayer& layer : model.fine_matcher) {
    const int out_dim = layer.spec.out_c, in_dim = layer.spec.in_c;
    SCOPED_TRACE(layer.spec.name);
    const auto& g = generic.layers.at(layer.spec.name);
    const auto& n = neon.layers.at(layer.spec.name);
    for (int o = 0; o < out_dim; ++o) {
      ASSERT_EQ(generic.data[g.bias_offset + o], layer.bias[o]);
      ASSERT_EQ(neon.data[n.bias_offset + o], layer.bias[o]);
      for (int i = 0; i < in_dim; ++i) {
        const float w = layer.weight[static_cast<size_t>(o) * in_dim + i];
        ASSERT_EQ(generic.data[g.weight_offset + static_cast<size_t>(i) * out_dim + o], w) << o << "," << i;
        ASSERT_EQ(neon.data[n.weight_offset + (static_cast<size_t>(o / 8) * in_dim + i) * 8 + o % 8], w) << o << "," << i;
        ASSERT_EQ(kernels::packed_linear_weight(WeightLayout::kTransposed, out_dim, in_dim,
                                                generic.data.data() + g.weight_offset, o, i), w);
        ASSERT_EQ(kernels::packed_linear_weight(WeightLayout::kOutputBlocked8, out_dim, in_dim,
                                                neon.data.data() + n.weight_offset, o, i), w);
      }
    }
  }
}

TEST(KernelSelection, GeneratedFineMatcherCallsTheSelectedKernel) {
  const FoldedModel model = numbered_model();
  const std::string generic = emit_fine_matcher_cc(model, pack_all(model, Isa::kGeneric), "test");
  const std::string neon = emit_fine_matcher_cc(model, pack_all(model, Isa::kNeon), "test");
  EXPECT_NE(generic.find("kernels::f32_linear__generic("), std::string::npos);
  EXPECT_NE(generic.find("kernels::WeightLayout::kTransposed"), std::string::npos);
  EXPECT_EQ(generic.find("__neon"), std::string::npos);
  EXPECT_NE(neon.find("#include \"runtime/kernels/arm/kernels_neon.h\""), std::string::npos);
  EXPECT_NE(neon.find("kernels::f32_linear__neon_8x8("), std::string::npos);
  EXPECT_NE(neon.find("kernels::WeightLayout::kOutputBlocked8"), std::string::npos);
  EXPECT_EQ(neon.find("kernels::f32_linear__generic("), std::string::npos);
}

}  // namespace
}  // namespace xfeat::codegen
