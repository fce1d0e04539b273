// The fine matcher MLP out of an ONNX graph (xfeat_dense_match.onnx), under the checkpoint's
// names: fine_matcher.{0,3,6,9,12}.weight [out,in] and .bias, and the unfolded BatchNorms
// fine_matcher.{1,4,7,10}.running_mean / running_var. A linear layer is a Gemm, or a MatMul
// with a constant weight plus an Add of a constant bias; [in,out] weights are transposed to
// PyTorch's [out,in]. A graph without such layers adds nothing; any other count throws.
#pragma once

#include "codegen/io/onnx_graph_view.h"
#include "codegen/model/tensor_map.h"

namespace xfeat::codegen {

void read_onnx_fine_matcher(const OnnxGraphView& view, TensorMap& out);

}  // namespace xfeat::codegen
