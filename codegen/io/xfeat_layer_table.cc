#include "codegen/io/xfeat_layer_table.h"

namespace xfeat::codegen {

const std::vector<ConvLayerSpec>& xfeat_conv_layers() {
  // One layer per line, in forward order, as in the model definition.
  // clang-format off
  static const std::vector<ConvLayerSpec> layers = {
      {"block1.0", 4, 1, 3, 1, true},
      {"block1.1", 8, 4, 3, 2, true},
      {"block1.2", 8, 8, 3, 1, true},
      {"block1.3", 24, 8, 3, 2, true},
      {"skip1.1", 24, 1, 1, 1, false},  // after AvgPool2d(4) of the input
      {"block2.0", 24, 24, 3, 1, true},
      {"block2.1", 24, 24, 3, 1, true},
      {"block3.0", 64, 24, 3, 2, true},
      {"block3.1", 64, 64, 3, 1, true},
      {"block3.2", 64, 64, 1, 1, true},
      {"block4.0", 64, 64, 3, 2, true},
      {"block4.1", 64, 64, 3, 1, true},
      {"block4.2", 64, 64, 3, 1, true},
      {"block5.0", 128, 64, 3, 2, true},
      {"block5.1", 128, 128, 3, 1, true},
      {"block5.2", 128, 128, 3, 1, true},
      {"block5.3", 64, 128, 1, 1, true},
      {"block_fusion.0", 64, 64, 3, 1, true},
      {"block_fusion.1", 64, 64, 3, 1, true},
      {"block_fusion.2", 64, 64, 1, 1, false},
      {"heatmap_head.0", 64, 64, 1, 1, true},
      {"heatmap_head.1", 64, 64, 1, 1, true},
      {"heatmap_head.2", 1, 64, 1, 1, false},
      {"keypoint_head.0", 64, 64, 1, 1, true},
      {"keypoint_head.1", 64, 64, 1, 1, true},
      {"keypoint_head.2", 64, 64, 1, 1, true},
      {"keypoint_head.3", 65, 64, 1, 1, false},
  };
  // clang-format on
  return layers;
}

const std::vector<LinearLayerSpec>& xfeat_fine_matcher_layers() {
  static const std::vector<LinearLayerSpec> layers = {
      {"fine_matcher.0", 512, 128, "fine_matcher.1"},
      {"fine_matcher.3", 512, 512, "fine_matcher.4"},
      {"fine_matcher.6", 512, 512, "fine_matcher.7"},
      {"fine_matcher.9", 512, 512, "fine_matcher.10"},
      {"fine_matcher.12", 64, 512, ""},
  };
  return layers;
}

}  // namespace xfeat::codegen
