// read_onnx on the real exports (BN folded backbone, renamed 352x480 backbone, dense matcher),
// checked against xfeat.pt, and on synthetic or edited graphs for every refusal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "codegen/codegen_error.h"
#include "codegen/io/checkpoint_reader.h"
#include "codegen/io/file_bytes.h"
#include "codegen/io/onnx_reader.h"
#include "codegen/model/xfeat_architecture.h"
#include "onnx/onnx_pb.h"
#include "tests/fuzz/seeds/onnx_model_builder.h"
#include "tests/support/shared_data.h"

namespace xfeat::codegen {
namespace {

using fuzz::BatchNormForm;
using fuzz::LinearForm;

std::vector<uint8_t> serialize(const onnx::ModelProto& model) {
  const std::string bytes = model.SerializeAsString();
  return std::vector<uint8_t>(bytes.begin(), bytes.end());
}

onnx::ModelProto parse_model(const std::string& path) {
  const std::vector<uint8_t> bytes = read_file_bytes(path);
  onnx::ModelProto model;
  EXPECT_TRUE(model.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())));
  return model;
}

std::string error_of(const onnx::ModelProto& model) {
  try {
    read_onnx(serialize(model), "edited.onnx");
  } catch (const CodegenError& e) {
    return e.what();
  }
  return "";
}

// Checkpoint names of the 27 convs once BatchNorm is folded into them.
std::vector<std::string> folded_backbone_names() {
  std::vector<std::string> names;
  for (const LayerSpec& spec : backbone_layers()) {
    const std::string prefix = weight_module(spec);
    names.push_back(prefix + ".bias");
    names.push_back(prefix + ".weight");
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> names_of(const TensorMap& tensors) {
  std::vector<std::string> names;
  for (const auto& entry : tensors) names.push_back(entry.first);
  return names;
}

const TensorMap& checkpoint() {
  static const TensorMap tensors =
      read_checkpoint_file(::xfeat::testing::shared_root() + "/weights/xfeat.pt");
  return tensors;
}

void expect_near(const Tensor& actual, const Tensor& expected, float tolerance,
                 const std::string& name) {
  ASSERT_EQ(actual.shape, expected.shape) << name;
  float worst = 0.0f;
  for (size_t i = 0; i < expected.data.size(); ++i) {
    worst = std::max(worst, std::fabs(actual.data[i] - expected.data[i]));
  }
  EXPECT_LE(worst, tolerance) << name;
}

// The checkpoint restricted to what a BN-kept export carries (no num_batches_tracked).
TensorMap checkpoint_without_counters() {
  TensorMap tensors;
  for (const auto& [name, tensor] : checkpoint()) {
    if (name.find("num_batches_tracked") == std::string::npos) tensors[name] = tensor;
  }
  return tensors;
}

TensorMap only_prefix(const TensorMap& tensors, const std::string& prefix, bool keep) {
  TensorMap out;
  for (const auto& [name, tensor] : tensors) {
    if ((name.rfind(prefix, 0) == 0) == keep) out[name] = tensor;
  }
  return out;
}

void remove_node(onnx::GraphProto& graph, const std::string& weight_input) {
  for (int i = 0; i < graph.node_size(); ++i) {
    const onnx::NodeProto& node = graph.node(i);
    if (node.op_type() == "Conv" && node.input(1) == weight_input) {
      graph.mutable_node()->DeleteSubrange(i, 1);
      return;
    }
  }
  FAIL() << "no Conv reads " << weight_input;
}

onnx::NodeProto* first_node(onnx::GraphProto& graph, const std::string& op) {
  for (onnx::NodeProto& node : *graph.mutable_node()) {
    if (node.op_type() == op) return &node;
  }
  return nullptr;
}

onnx::TensorProto* initializer(onnx::GraphProto& graph, const std::string& name) {
  for (onnx::TensorProto& t : *graph.mutable_initializer()) {
    if (t.name() == name) return &t;
  }
  return nullptr;
}

TEST(OnnxReader, FoldedBackboneExport) {
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat_backbone.onnx");
  const TensorMap tensors = read_onnx_file(path);
  EXPECT_EQ(names_of(tensors), folded_backbone_names());
  for (const LayerSpec& spec : backbone_layers()) {
    const std::string prefix = weight_module(spec);
    EXPECT_EQ(tensors.at(prefix + ".weight").shape, weight_shape(spec)) << spec.name;
    EXPECT_EQ(tensors.at(prefix + ".bias").shape, (std::vector<int64_t>{spec.out_c}));
  }
}

// w_onnx = w_pt / sqrt(var + eps) per output channel, b_onnx = -mean / sqrt(var + eps).
TEST(OnnxReader, FoldedWeightsAgreeWithTheCheckpoint) {
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat_backbone.onnx");
  XFEAT_REQUIRE_SHARED(pt, "weights/xfeat.pt");
  const TensorMap folded = read_onnx_file(path);
  for (const std::string layer : {"block1.0", "block3.2", "block5.1", "keypoint_head.0"}) {
    const Tensor& w_pt = checkpoint().at(layer + ".layer.0.weight");
    const Tensor& mean = checkpoint().at(layer + ".layer.1.running_mean");
    const Tensor& var = checkpoint().at(layer + ".layer.1.running_var");
    Tensor w_expected = w_pt;
    Tensor b_expected;
    b_expected.shape = mean.shape;
    const size_t per_channel = w_pt.data.size() / mean.data.size();
    for (size_t o = 0; o < mean.data.size(); ++o) {
      const float scale = 1.0f / std::sqrt(var.data[o] + static_cast<float>(kBatchNormEps));
      for (size_t k = 0; k < per_channel; ++k) w_expected.data[o * per_channel + k] *= scale;
      b_expected.data.push_back(-mean.data[o] * scale);
    }
    expect_near(folded.at(layer + ".layer.0.weight"), w_expected, 1e-5f, layer + " weight");
    expect_near(folded.at(layer + ".layer.0.bias"), b_expected, 1e-5f, layer + " bias");
  }
  for (const std::string plain :
       {"skip1.1", "block_fusion.2", "heatmap_head.2", "keypoint_head.3"}) {
    expect_near(folded.at(plain + ".weight"), checkpoint().at(plain + ".weight"), 1e-6f, plain);
    expect_near(folded.at(plain + ".bias"), checkpoint().at(plain + ".bias"), 1e-6f, plain);
  }
}

// Every initializer named "c.block1_0.weight"-style: mapped by name, same weights as the
// 640x640 export.
TEST(OnnxReader, RenamedBackboneExportMapsByName) {
  XFEAT_REQUIRE_SHARED(renamed_path, "weights/xfeat_backbone_352x480.onnx");
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat_backbone.onnx");
  const TensorMap renamed = read_onnx_file(renamed_path);
  const TensorMap reference = read_onnx_file(path);
  ASSERT_EQ(names_of(renamed), names_of(reference));
  for (const auto& [name, tensor] : reference) expect_near(renamed.at(name), tensor, 1e-5f, name);
}

TEST(OnnxReader, MissingConvIsNamed) {
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat_backbone.onnx");
  onnx::ModelProto model = parse_model(path);
  remove_node(*model.mutable_graph(), "keypoint_head.3.weight");
  std::string error = error_of(model);
  EXPECT_NE(error.find("ONNX graph has 26 Conv nodes, XFeat needs 27: missing keypoint_head.3 "
                       "[65,64,1,1] s1"),
            std::string::npos)
      << error;

  model = parse_model(path);
  remove_node(*model.mutable_graph(), "1268");  // block1.0, numbered by the exporter
  error = error_of(model);
  EXPECT_NE(error.find("missing block1.0 [4,1,3,3] s1"), std::string::npos) << error;

  // Named exports are mapped by name, so the gap is found the same way.
  XFEAT_REQUIRE_SHARED(renamed_path, "weights/xfeat_backbone_352x480.onnx");
  model = parse_model(renamed_path);
  remove_node(*model.mutable_graph(), "c.block4_1.weight");
  error = error_of(model);
  EXPECT_NE(error.find("has 26 Conv nodes, XFeat needs 27: missing block4.1 [64,64,3,3] s1"),
            std::string::npos)
      << error;
}

TEST(OnnxReader, CanonicalNameMustSitAtItsPosition) {
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat_backbone.onnx");
  onnx::ModelProto model = parse_model(path);
  onnx::GraphProto& graph = *model.mutable_graph();
  // Rename block2.0's numbered weight "1280" to block2.1's canonical name.
  initializer(graph, "1280")->set_name("block2.1.layer.0.weight");
  for (onnx::NodeProto& node : *graph.mutable_node()) {
    if (node.op_type() == "Conv" && node.input(1) == "1280")
      node.set_input(1, "block2.1.layer.0.weight");
  }
  const std::string error = error_of(model);
  EXPECT_NE(error.find("'block2.1.layer.0.weight' of Conv node 'Conv_17' names block2.1, but the "
                       "node sits where XFeat has block2.0"),
            std::string::npos)
      << error;
}

TEST(OnnxReader, MisshapedWeightIsNamed) {
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat_backbone.onnx");
  onnx::ModelProto model = parse_model(path);
  initializer(*model.mutable_graph(), "1292")->set_dims(1, 63);  // block3.2 [64,64,1,1]
  const std::string error = error_of(model);
  EXPECT_NE(error.find("should be XFeat's block3.2 [64,64,1,1] s1 but is [64,63,1,1] s1"),
            std::string::npos)
      << error;
}

TEST(OnnxReader, DenseMatchExportGivesTheCheckpointFineMatcher) {
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat_dense_match.onnx");
  XFEAT_REQUIRE_SHARED(pt, "weights/xfeat.pt");
  const TensorMap tensors = read_onnx_file(path);
  ASSERT_EQ(tensors.size(), 18u);  // 5 x (weight, bias) + 4 x (running_mean, running_var)
  for (const auto& [name, tensor] : tensors) {
    ASSERT_EQ(name.rfind("fine_matcher.", 0), 0u) << name;
    expect_near(tensor, checkpoint().at(name), 1e-6f, name);
  }
}

// BN kept: the Conv -> BatchNormalization form, built here from xfeat.pt itself.
TEST(OnnxReader, BatchNormKeptBackboneRoundTrips) {
  XFEAT_REQUIRE_SHARED(pt, "weights/xfeat.pt");
  const TensorMap backbone =
      only_prefix(checkpoint_without_counters(), "fine_matcher.", /*keep=*/false);
  for (bool canonical_names : {false, true}) {
    const onnx::ModelProto model =
        fuzz::xfeat_backbone_model(&backbone, {BatchNormForm::kKept, canonical_names});
    const TensorMap tensors = read_onnx(serialize(model), "kept.onnx");
    ASSERT_EQ(names_of(tensors), names_of(backbone)) << canonical_names;
    for (const auto& [name, tensor] : backbone) expect_near(tensors.at(name), tensor, 0.0f, name);
  }
}

TEST(OnnxReader, NamedGraphMapsByNameInAnyNodeOrder) {
  XFEAT_REQUIRE_SHARED(pt, "weights/xfeat.pt");
  const TensorMap backbone =
      only_prefix(checkpoint_without_counters(), "fine_matcher.", /*keep=*/false);
  onnx::ModelProto model =
      fuzz::xfeat_backbone_model(&backbone, {BatchNormForm::kKept, /*canonical_names=*/true});
  auto* nodes = model.mutable_graph()->mutable_node();
  std::reverse(nodes->begin(), nodes->end());
  const TensorMap tensors = read_onnx(serialize(model), "reversed.onnx");
  for (const auto& [name, tensor] : backbone) expect_near(tensors.at(name), tensor, 0.0f, name);
}

TEST(OnnxReader, MatMulAddFineMatcherIsTransposedBack) {
  XFEAT_REQUIRE_SHARED(pt, "weights/xfeat.pt");
  const TensorMap fine = only_prefix(checkpoint_without_counters(), "fine_matcher.", true);
  for (LinearForm form : {LinearForm::kGemm, LinearForm::kMatMulAdd}) {
    const TensorMap tensors =
        read_onnx(serialize(fuzz::xfeat_fine_matcher_model(&fine, form)), "mlp.onnx");
    ASSERT_EQ(names_of(tensors), names_of(fine));
    for (const auto& [name, tensor] : fine) expect_near(tensors.at(name), tensor, 0.0f, name);
  }
}

TEST(OnnxReader, BatchNormWithAffinePartIsRefused) {
  XFEAT_REQUIRE_SHARED(pt, "weights/xfeat.pt");
  const std::vector<float> twos(4, 2.0f);
  const TensorMap backbone = only_prefix(checkpoint_without_counters(), "fine_matcher.", false);
  onnx::ModelProto full = fuzz::xfeat_backbone_model(&backbone, {BatchNormForm::kKept, false});
  onnx::NodeProto* constant = first_node(*full.mutable_graph(), "Constant");
  fuzz::set_float_tensor(*constant->mutable_attribute(0)->mutable_t(), "", {4}, &twos);
  std::string error = error_of(full);
  EXPECT_NE(error.find("BatchNormalization node '/block1.0.layer.1/BatchNormalization' "
                       "(block1.0.layer.1): its scale holds 2.000000"),
            std::string::npos)
      << error;

  full = fuzz::xfeat_backbone_model(&backbone, {BatchNormForm::kKept, false});
  onnx::NodeProto* bn = first_node(*full.mutable_graph(), "BatchNormalization");
  for (onnx::AttributeProto& a : *bn->mutable_attribute()) {
    if (a.name() == "epsilon") a.set_f(1e-3f);
  }
  error = error_of(full);
  EXPECT_NE(error.find("has epsilon 0.001000, XFeat's BatchNorm uses 1e-5"), std::string::npos)
      << error;
}

TEST(OnnxReader, OnlyEmbeddedFloatWeights) {
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat_backbone.onnx");
  onnx::ModelProto model = parse_model(path);
  onnx::TensorProto* weight = initializer(*model.mutable_graph(), "1268");
  weight->set_data_type(onnx::TensorProto::DOUBLE);
  std::string error = error_of(model);
  EXPECT_NE(error.find("weight '1268' of Conv node 'Conv_4' (block1.0) has data type DOUBLE, "
                       "only FLOAT weights are supported"),
            std::string::npos)
      << error;

  model = parse_model(path);
  weight = initializer(*model.mutable_graph(), "1268");
  weight->clear_raw_data();
  weight->set_data_location(onnx::TensorProto::EXTERNAL);
  onnx::StringStringEntryProto* location = weight->add_external_data();
  location->set_key("location");
  location->set_value("weights.bin");
  error = error_of(model);
  EXPECT_NE(error.find("'1268'"), std::string::npos) << error;
  EXPECT_NE(error.find("external file"), std::string::npos) << error;

  model = parse_model(path);
  weight = initializer(*model.mutable_graph(), "1268");
  weight->mutable_raw_data()->resize(10);
  error = error_of(model);
  EXPECT_NE(error.find("has 10 bytes of raw_data, [4,1,3,3] needs 144"), std::string::npos)
      << error;
}

TEST(OnnxReader, PartialFilesReturnWhatTheyHave) {
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat_backbone.onnx");
  XFEAT_REQUIRE_SHARED(dense, "weights/xfeat_dense_match.onnx");
  for (const auto& [name, tensor] : read_onnx_file(path)) {
    EXPECT_EQ(name.find("fine_matcher"), std::string::npos) << name;
  }
  for (const auto& [name, tensor] : read_onnx_file(dense)) {
    EXPECT_EQ(name.rfind("fine_matcher.", 0), 0u) << name;
  }
}

TEST(OnnxReader, RefusesWhatIsNoXFeatModel) {
  auto error_for = [](const std::vector<uint8_t>& bytes) -> std::string {
    try {
      read_onnx(bytes, "junk.onnx");
    } catch (const CodegenError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_for({}).find("junk.onnx is empty"), std::string::npos);
  EXPECT_NE(error_for({0xff, 0xff, 0xff, 0xff, 0x0f}).find("junk.onnx is not an ONNX model"),
            std::string::npos);
  const std::string text = "this is a text file, not a protobuf";
  EXPECT_NE(error_for(std::vector<uint8_t>(text.begin(), text.end())).find("not an ONNX model"),
            std::string::npos);
  std::vector<uint8_t> noise(4096);
  uint32_t state = 12345;
  for (uint8_t& b : noise) b = static_cast<uint8_t>((state = state * 1103515245u + 12345u) >> 24);
  EXPECT_THROW(read_onnx(noise, "noise.onnx"), CodegenError);

  const std::string lone = error_of(fuzz::single_conv_model(false));
  EXPECT_NE(lone.find("ONNX graph has 1 Conv nodes, XFeat needs 27"), std::string::npos) << lone;
  const std::string gemm = error_of(fuzz::single_gemm_model());
  EXPECT_NE(gemm.find("the fine matcher needs 5"), std::string::npos) << gemm;
  onnx::ModelProto relu_only;
  onnx::NodeProto* relu = relu_only.mutable_graph()->add_node();
  relu->set_op_type("Relu");
  EXPECT_NE(error_of(relu_only).find("neither XFeat's Conv layers nor its fine matcher"),
            std::string::npos);
}

}  // namespace
}  // namespace xfeat::codegen
