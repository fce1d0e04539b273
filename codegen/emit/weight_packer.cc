#include "codegen/emit/weight_packer.h"

#include "codegen/codegen_error.h"
#include "runtime/kernels/weight_layout.h"

namespace xfeat::codegen {
namespace {

constexpr size_t kAlignFloats = 16;  // 64 bytes: a cache line, and any SIMD width we target

size_t append_aligned(std::vector<float>* data, const std::vector<float>& values) {
  data->resize((data->size() + kAlignFloats - 1) / kAlignFloats * kAlignFloats, 0.0f);
  const size_t offset = data->size();
  data->insert(data->end(), values.begin(), values.end());
  return offset;
}

}  // namespace

PackedWeights pack_backbone(const FoldedModel& model, Isa isa) {
  PackedWeights packed;
  packed.isa = isa;
  for (const FoldedLayer& layer : model.backbone) {
    // The layout of the kernel this layer's op runs on `isa`.
    const kernels::WeightLayout layout = select_kernel(conv_op_kind(layer.spec), isa, {layer.spec.in_c, layer.spec.out_c}).layout;
    const int taps = layer.spec.kernel * layer.spec.kernel;
    std::vector<float> weight(kernels::packed_weight_floats(layout, layer.spec.out_c, layer.spec.in_c, taps));
    std::vector<float> bias(kernels::packed_bias_floats(layout, layer.spec.out_c));
    if (layer.weight.size() != static_cast<size_t>(layer.spec.out_c) * layer.spec.in_c * taps ||
        layer.bias.size() != static_cast<size_t>(layer.spec.out_c))
      throw CodegenError("layer " + layer.spec.name + ": folded tensor sizes do not match its shape");
    kernels::pack_conv_weights(layout, layer.spec.out_c, layer.spec.in_c, taps, layer.weight.data(),
                               layer.bias.data(), weight.data(), bias.data());
    PackedWeights::Slot slot;
    slot.weight_offset = append_aligned(&packed.data, weight);
    slot.bias_offset = append_aligned(&packed.data, bias);
    packed.layers[layer.spec.name] = slot;
  }
  return packed;
}

void pack_fine_matcher(const FoldedModel& model, PackedWeights* packed) {
  // The layout of the linear kernel the fine_matcher runs on the weights' ISA.
  const kernels::WeightLayout layout = select_kernel(OpKind::kLinear, packed->isa).layout;
  for (const FoldedLayer& layer : model.fine_matcher) {
    const int out_dim = layer.spec.out_c, in_dim = layer.spec.in_c;
    if (layer.weight.size() != static_cast<size_t>(out_dim) * in_dim || layer.bias.size() != static_cast<size_t>(out_dim))
      throw CodegenError("layer " + layer.spec.name + ": folded tensor sizes do not match its shape");
    std::vector<float> weight(kernels::packed_weight_floats(layout, out_dim, in_dim, 1));
    std::vector<float> bias(kernels::packed_bias_floats(layout, out_dim));
    kernels::pack_linear_weights(layout, out_dim, in_dim, layer.weight.data(), layer.bias.data(), weight.data(),
                                 bias.data());
    PackedWeights::Slot slot;
    slot.weight_offset = append_aligned(&packed->data, weight);
    slot.bias_offset = append_aligned(&packed->data, bias);
    packed->layers[layer.spec.name] = slot;
  }
}

}  // namespace xfeat::codegen
