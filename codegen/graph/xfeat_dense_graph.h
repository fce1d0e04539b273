// XFeat*'s dense-extraction graphs (XFeatReference._dense on F.interpolate(x, scale_factor=s)):
// one per image scale, computing only what match_star reads, the dense descriptors and the
// reliability map. No keypoint head, heatmap or normalised descriptor map.
#pragma once

#include <string>

#include "codegen/graph/graph.h"

namespace xfeat::codegen {

// The two scales of detect_and_compute_dense (s1, s2), in the order the points are concatenated.
constexpr double kStarScales[] = {0.6, 1.3};

// frame -> u8/255 -> bilinear by `scale` (output floor(frame * scale), as torch) -> bilinear to
// multiples of 32 (resize32) -> instance norm -> backbone -> feats and reliability. Throws
// CodegenError when the scaled image is below 32x32.
Graph build_xfeat_dense_graph(int frame_w, int frame_h, double scale);

// "480x360_s0_6": frame size and scale, the suffix of the generated names.
std::string dense_graph_symbol(const Graph& g);

}  // namespace xfeat::codegen
