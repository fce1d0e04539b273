#include "codegen/emit/weight_packer.h"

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

PackedWeights pack_backbone(const FoldedModel& model) {
  PackedWeights packed;
  for (const FoldedLayer& layer : model.backbone) {
    PackedWeights::Slot slot;
    slot.weight_offset = append_aligned(&packed.data, layer.weight);
    slot.bias_offset = append_aligned(&packed.data, layer.bias);
    packed.layers[layer.spec.name] = slot;
  }
  return packed;
}

}  // namespace xfeat::codegen
