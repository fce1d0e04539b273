#include "codegen/model/xfeat_architecture.h"

namespace xfeat::codegen {
namespace {

LayerSpec basic(const std::string& name, int in_c, int out_c, int k, int stride) {
  return {name, LayerKind::kConvBnRelu, out_c, in_c, k, stride, name + ".layer.1"};
}
LayerSpec plain(const std::string& name, int in_c, int out_c) {
  return {name, LayerKind::kConv, out_c, in_c, 1, 1, ""};
}

}  // namespace

const std::vector<LayerSpec>& backbone_layers() {
  static const std::vector<LayerSpec> layers = {
      basic("block1.0", 1, 4, 3, 1),      basic("block1.1", 4, 8, 3, 2),
      basic("block1.2", 8, 8, 3, 1),      basic("block1.3", 8, 24, 3, 2),
      plain("skip1.1", 1, 24),            basic("block2.0", 24, 24, 3, 1),
      basic("block2.1", 24, 24, 3, 1),    basic("block3.0", 24, 64, 3, 2),
      basic("block3.1", 64, 64, 3, 1),    basic("block3.2", 64, 64, 1, 1),
      basic("block4.0", 64, 64, 3, 2),    basic("block4.1", 64, 64, 3, 1),
      basic("block4.2", 64, 64, 3, 1),    basic("block5.0", 64, 128, 3, 2),
      basic("block5.1", 128, 128, 3, 1),  basic("block5.2", 128, 128, 3, 1),
      basic("block5.3", 128, 64, 1, 1),   basic("block_fusion.0", 64, 64, 3, 1),
      basic("block_fusion.1", 64, 64, 3, 1), plain("block_fusion.2", 64, 64),
      basic("heatmap_head.0", 64, 64, 1, 1), basic("heatmap_head.1", 64, 64, 1, 1),
      plain("heatmap_head.2", 64, 1),     basic("keypoint_head.0", 64, 64, 1, 1),
      basic("keypoint_head.1", 64, 64, 1, 1), basic("keypoint_head.2", 64, 64, 1, 1),
      plain("keypoint_head.3", 64, 65),
  };
  return layers;
}

const std::vector<LayerSpec>& fine_matcher_layers() {
  static const std::vector<LayerSpec> layers = {
      {"fine_matcher.0", LayerKind::kLinearBnRelu, 512, 128, 0, 1, "fine_matcher.1"},
      {"fine_matcher.3", LayerKind::kLinearBnRelu, 512, 512, 0, 1, "fine_matcher.4"},
      {"fine_matcher.6", LayerKind::kLinearBnRelu, 512, 512, 0, 1, "fine_matcher.7"},
      {"fine_matcher.9", LayerKind::kLinearBnRelu, 512, 512, 0, 1, "fine_matcher.10"},
      {"fine_matcher.12", LayerKind::kLinear, 64, 512, 0, 1, ""},
  };
  return layers;
}

std::vector<int64_t> weight_shape(const LayerSpec& layer) {
  if (layer.kernel == 0) return {layer.out_c, layer.in_c};
  return {layer.out_c, layer.in_c, layer.kernel, layer.kernel};
}

std::string weight_module(const LayerSpec& layer) {
  return layer.kind == LayerKind::kConvBnRelu ? layer.name + ".layer.0" : layer.name;
}

}  // namespace xfeat::codegen
