// Synthetic ONNX models shaped like XFeat exports, for reader tests and fuzz seeds:
//   - the 27-conv backbone with BatchNorm folded (Conv weight+bias) or kept (Conv ->
//     BatchNormalization with constant scale 1 / B 0), optionally with canonical tensor names;
//   - the fine-matcher MLP as Gemm(transB=1) or MatMul+Add, each followed by BatchNormalization.
// With weights, tensors hold the values of a canonical TensorMap (e.g. read from xfeat.pt);
// without, they carry dims only, which keeps fuzz seeds small.
#pragma once

#include <string>

#include "codegen/model/tensor_map.h"
#include "onnx/onnx_pb.h"

namespace xfeat::fuzz {

enum class BatchNormForm { kFolded, kKept };
enum class LinearForm { kGemm, kMatMulAdd };

struct BackboneOptions {
  BatchNormForm batchnorm = BatchNormForm::kFolded;
  bool canonical_names = false;  // "block1.0.layer.0.weight" instead of exporter numbers
};

// kFolded needs P.layer.0.weight/bias (or P.weight/bias); kKept needs the checkpoint's
// P.layer.0.weight and P.layer.1.running_mean/var. `weights` may be nullptr (dims only).
onnx::ModelProto xfeat_backbone_model(const codegen::TensorMap* weights,
                                      const BackboneOptions& options);

// Needs fine_matcher.{0,3,6,9,12}.weight/bias and fine_matcher.{1,4,7,10}.running_mean/var.
onnx::ModelProto xfeat_fine_matcher_model(const codegen::TensorMap* weights, LinearForm form);

// Smallest models that still reach the layer mappers: one Conv (+ BatchNormalization), one Gemm.
onnx::ModelProto single_conv_model(bool with_batchnorm);
onnx::ModelProto single_gemm_model();

// Replaces `proto` by a FLOAT tensor of `shape` with `values` as raw_data (none if null).
void set_float_tensor(onnx::TensorProto& proto, const std::string& name,
                      const std::vector<int64_t>& shape, const std::vector<float>* values);

}  // namespace xfeat::fuzz
