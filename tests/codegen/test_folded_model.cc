// Validation against the architecture and BatchNorm folding (fold_model, fold_batch_norm).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "codegen/codegen_error.h"
#include "codegen/io/checkpoint_reader.h"
#include "codegen/model/folded_model.h"
#include "tests/support/shared_data.h"

namespace xfeat::codegen {
namespace {

// A complete checkpoint-form tensor set with random values, built from the architecture itself.
TensorMap synthetic_checkpoint(bool with_fine_matcher) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  TensorMap t;
  auto add = [&](const std::string& name, std::vector<int64_t> shape, float lo = -1.0f) {
    Tensor x;
    x.shape = shape;
    x.data.resize(element_count(shape));
    for (float& v : x.data) v = lo >= 0 ? 0.5f + std::fabs(u(rng)) : u(rng);
    t[name] = x;
  };
  auto add_layers = [&](const std::vector<LayerSpec>& layers) {
    for (const auto& l : layers) {
      const bool conv_bn = l.kind == LayerKind::kConvBnRelu;
      const std::string w = conv_bn ? l.name + ".layer.0" : l.name;
      add(w + ".weight", weight_shape(l));
      if (!conv_bn) add(w + ".bias", {l.out_c});
      if (!l.bn_name.empty()) {
        add(l.bn_name + ".running_mean", {l.out_c});
        add(l.bn_name + ".running_var", {l.out_c}, 0.0f);
        Tensor counter;
        counter.data = {12345};
        counter.is_float = false;
        t[l.bn_name + ".num_batches_tracked"] = counter;
      }
    }
  };
  add_layers(backbone_layers());
  if (with_fine_matcher) add_layers(fine_matcher_layers());
  return t;
}

std::string error_of(const TensorMap& t) {
  try {
    fold_model(t, "test.pt");
  } catch (const CodegenError& e) {
    return e.what();
  }
  return "";
}

TEST(FoldBatchNorm, MatchesUnfoldedMath) {
  // A 1x1 conv (3 -> 2) followed by BatchNorm(affine=False), against its folded version.
  std::vector<float> w = {0.5f, -1.0f, 2.0f, 0.25f, 0.75f, -0.5f};
  std::vector<float> b;  // conv without bias, as in XFeat's BasicLayer
  const std::vector<float> mean = {0.3f, -0.2f}, var = {0.04f, 2.5f};
  const float x[3] = {1.5f, -0.5f, 0.25f};
  double unfolded[2];
  for (int o = 0; o < 2; ++o) {
    double y = 0;
    for (int i = 0; i < 3; ++i) y += w[o * 3 + i] * x[i];
    unfolded[o] = (y - mean[o]) / std::sqrt(var[o] + 1e-5);
  }
  fold_batch_norm(&w, &b, 2, mean, var, 1e-5);
  ASSERT_EQ(b.size(), 2u);
  for (int o = 0; o < 2; ++o) {
    double y = b[o];
    for (int i = 0; i < 3; ++i) y += w[o * 3 + i] * x[i];
    EXPECT_NEAR(y, unfolded[o], 1e-6) << "channel " << o;
  }
}

TEST(FoldBatchNorm, KeepsAnExistingBias) {
  std::vector<float> w = {2.0f}, b = {1.0f};
  fold_batch_norm(&w, &b, 1, {0.5f}, {4.0f - 1e-5f}, 1e-5);
  EXPECT_NEAR(w[0], 1.0f, 1e-6);
  EXPECT_NEAR(b[0], 0.25f, 1e-6);  // (1 - 0.5) / 2
}

TEST(FoldModel, AcceptsTheCheckpointForm) {
  const FoldedModel m = fold_model(synthetic_checkpoint(true), "test.pt");
  EXPECT_EQ(m.backbone.size(), 27u);
  EXPECT_EQ(m.fine_matcher.size(), 5u);
  for (const auto& l : m.backbone) EXPECT_EQ(l.bias.size(), static_cast<size_t>(l.spec.out_c)) << l.spec.name;
}

TEST(FoldModel, AcceptsTheFoldedFormWithoutFineMatcher) {
  TensorMap t;
  for (const auto& l : backbone_layers()) {
    const std::string w = l.kind == LayerKind::kConvBnRelu ? l.name + ".layer.0" : l.name;
    t[w + ".weight"] = Tensor{weight_shape(l), std::vector<float>(element_count(weight_shape(l)), 0.1f), true};
    t[w + ".bias"] = Tensor{{l.out_c}, std::vector<float>(l.out_c, 0.2f), true};
  }
  const FoldedModel m = fold_model(t, "folded.onnx");
  EXPECT_TRUE(m.fine_matcher.empty());
  EXPECT_FLOAT_EQ(m.backbone_layer("block3.1").bias[5], 0.2f);
}

TEST(FoldModel, NamesAMissingTensor) {
  TensorMap t = synthetic_checkpoint(false);
  t.erase("block4.1.layer.1.running_var");
  EXPECT_NE(error_of(t).find("missing tensor block4.1.layer.1.running_var"), std::string::npos) << error_of(t);
  t = synthetic_checkpoint(false);
  t.erase("keypoint_head.3.bias");
  EXPECT_NE(error_of(t).find("missing tensor keypoint_head.3.bias (expected shape [65])"), std::string::npos)
      << error_of(t);
}

TEST(FoldModel, NamesAMisshapedTensor) {
  TensorMap t = synthetic_checkpoint(false);
  t["block5.1.layer.0.weight"].shape = {128, 64, 3, 6};
  EXPECT_NE(error_of(t).find("tensor block5.1.layer.0.weight has shape [128,64,3,6], expected [128,128,3,3]"),
            std::string::npos)
      << error_of(t);
}

TEST(FoldModel, NamesAnUnexpectedTensor) {
  TensorMap t = synthetic_checkpoint(false);
  t["block6.0.layer.0.weight"] = Tensor{{1}, {0.0f}, true};
  EXPECT_NE(error_of(t).find("unexpected tensor block6.0.layer.0.weight"), std::string::npos) << error_of(t);
}

TEST(FoldModel, FineMatcherIsAllOrNothing) {
  TensorMap t = synthetic_checkpoint(true);
  t.erase("fine_matcher.12.weight");
  EXPECT_NE(error_of(t).find("missing tensor fine_matcher.12.weight"), std::string::npos) << error_of(t);
}

TEST(FoldModel, RejectsNonFiniteWeights) {
  TensorMap t = synthetic_checkpoint(false);
  t["block2.0.layer.0.weight"].data[7] = std::nanf("");
  EXPECT_NE(error_of(t).find("block2.0 has a NaN or infinite weight"), std::string::npos) << error_of(t);
  t = synthetic_checkpoint(false);
  t["block2.0.layer.1.running_var"].data[0] = -1.0f;
  EXPECT_NE(error_of(t).find("running_var"), std::string::npos) << error_of(t);
}

TEST(FoldModel, OfficialCheckpoint) {
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat.pt");
  const TensorMap t = read_checkpoint_file(path);
  ASSERT_EQ(t.size(), 122u);
  const FoldedModel m = fold_model(t, path);
  EXPECT_EQ(m.backbone.size(), 27u);
  EXPECT_EQ(m.fine_matcher.size(), 5u);
  // Folding by hand for one weight of block1.0: w / sqrt(var + eps), bias -mean / sqrt(var + eps).
  const auto& w = t.at("block1.0.layer.0.weight").data;
  const float mean = t.at("block1.0.layer.1.running_mean").data[2];
  const float var = t.at("block1.0.layer.1.running_var").data[2];
  const auto& folded = m.backbone_layer("block1.0");
  EXPECT_NEAR(folded.weight[2 * 9 + 4], w[2 * 9 + 4] / std::sqrt(var + 1e-5), 1e-6);
  EXPECT_NEAR(folded.bias[2], -mean / std::sqrt(var + 1e-5), 1e-6);
}

}  // namespace
}  // namespace xfeat::codegen
