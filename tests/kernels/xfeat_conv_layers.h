// Every convolution of one XFeat forward pass on a 480x352 frame (the 360-row camera frame resized
// to a multiple of 32), in execution order: the shapes the kernels must get right and fast.
// Totals 0.72 GMAC.
#pragma once

namespace xfeat::kernels::testing {

struct XFeatConvLayer {
  const char* name;
  int kernel;  // 1 or 3
  int stride;  // 1 or 2
  int in_c, out_c;
  int in_h, in_w;
};

inline constexpr XFeatConvLayer kXFeatConvLayers[] = {
    {"block1.0", 3, 1, 1, 4, 352, 480},
    {"block1.1", 3, 2, 4, 8, 352, 480},
    {"block1.2", 3, 1, 8, 8, 176, 240},
    {"block1.3", 3, 2, 8, 24, 176, 240},
    {"skip1.1", 1, 1, 1, 24, 88, 120},
    {"block2.0", 3, 1, 24, 24, 88, 120},
    {"block2.1", 3, 1, 24, 24, 88, 120},
    {"block3.0", 3, 2, 24, 64, 88, 120},
    {"block3.1", 3, 1, 64, 64, 44, 60},
    {"block3.2", 1, 1, 64, 64, 44, 60},
    {"block4.0", 3, 2, 64, 64, 44, 60},
    {"block4.1", 3, 1, 64, 64, 22, 30},
    {"block4.2", 3, 1, 64, 64, 22, 30},
    {"block5.0", 3, 2, 64, 128, 22, 30},
    {"block5.1", 3, 1, 128, 128, 11, 15},
    {"block5.2", 3, 1, 128, 128, 11, 15},
    {"block5.3", 1, 1, 128, 64, 11, 15},
    {"block_fusion.0", 3, 1, 64, 64, 44, 60},
    {"block_fusion.1", 3, 1, 64, 64, 44, 60},
    {"block_fusion.2", 1, 1, 64, 64, 44, 60},
    {"heatmap_head.0", 1, 1, 64, 64, 44, 60},
    {"heatmap_head.1", 1, 1, 64, 64, 44, 60},
    {"heatmap_head.2", 1, 1, 64, 1, 44, 60},
    {"keypoint_head.0", 1, 1, 64, 64, 44, 60},
    {"keypoint_head.1", 1, 1, 64, 64, 44, 60},
    {"keypoint_head.2", 1, 1, 64, 64, 44, 60},
    {"keypoint_head.3", 1, 1, 64, 65, 44, 60},
};

inline int out_size(const XFeatConvLayer& layer, int size) { return layer.stride == 2 ? (size + 1) / 2 : size; }

inline double multiply_adds(const XFeatConvLayer& layer) {
  return static_cast<double>(layer.kernel) * layer.kernel * layer.in_c * layer.out_c * out_size(layer, layer.in_h) *
         out_size(layer, layer.in_w);
}

}  // namespace xfeat::kernels::testing
