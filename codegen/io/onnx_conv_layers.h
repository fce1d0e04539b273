// XFeat's 27 convolutions out of an ONNX graph, under the checkpoint's names.
//   BN folded (bias present, no BatchNormalization after the Conv):
//     BasicLayer P -> P.layer.0.weight, P.layer.0.bias
//   BN kept (Conv -> BatchNormalization):
//     BasicLayer P -> P.layer.0.weight, P.layer.1.running_mean, P.layer.1.running_var
//                     (+ P.layer.0.bias if the Conv has one)
//   plain Conv P (skip1.1, block_fusion.2, heatmap_head.2, keypoint_head.3) -> P.weight, P.bias
// A graph without Conv nodes adds nothing; any other count, order or shape throws.
#pragma once

#include "codegen/io/onnx_graph_view.h"
#include "codegen/model/tensor_map.h"

namespace xfeat::codegen {

void read_onnx_conv_layers(const OnnxGraphView& view, TensorMap& out);

}  // namespace xfeat::codegen
