#include "tests/fuzz/seeds/onnx_model_builder.h"

#include <cstring>
#include <stdexcept>

#include "codegen/model/xfeat_architecture.h"

namespace xfeat::fuzz {
namespace {

using codegen::Tensor;
using codegen::TensorMap;

constexpr int64_t kOnnxOpset = 17;

onnx::ModelProto empty_model(const std::string& graph_name) {
  onnx::ModelProto model;
  model.set_ir_version(8);
  model.set_producer_name("xfeat-edge test fixture");
  model.add_opset_import()->set_version(kOnnxOpset);
  model.mutable_graph()->set_name(graph_name);
  return model;
}

const std::vector<float>* lookup(const TensorMap* weights, const std::string& name) {
  if (!weights) return nullptr;
  auto it = weights->find(name);
  if (it == weights->end()) throw std::runtime_error("fixture needs tensor '" + name + "'");
  return &it->second.data;
}

void add_initializer(onnx::GraphProto& graph, const std::string& name,
                     const std::vector<int64_t>& shape, const std::vector<float>* values) {
  set_float_tensor(*graph.add_initializer(), name, shape, values);
}

void add_ints(onnx::NodeProto& node, const std::string& name, std::vector<int64_t> values) {
  onnx::AttributeProto* a = node.add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INTS);
  for (int64_t v : values) a->add_ints(v);
}

void add_int(onnx::NodeProto& node, const std::string& name, int64_t value) {
  onnx::AttributeProto* a = node.add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INT);
  a->set_i(value);
}

void add_float(onnx::NodeProto& node, const std::string& name, float value) {
  onnx::AttributeProto* a = node.add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::FLOAT);
  a->set_f(value);
}

onnx::NodeProto& add_node(onnx::GraphProto& graph, const std::string& op, const std::string& name,
                          std::vector<std::string> inputs, const std::string& output) {
  onnx::NodeProto* node = graph.add_node();
  node->set_op_type(op);
  node->set_name(name);
  for (const std::string& input : inputs) node->add_input(input);
  node->add_output(output);
  return *node;
}

// BatchNormalization over `channels` with XFeat's identity affine part, scale and B held in
// Constant nodes as torch.onnx exports them.
std::string add_batchnorm(onnx::GraphProto& graph, const std::string& prefix,
                          const std::string& input, int64_t channels, const std::string& mean,
                          const std::string& var) {
  const std::vector<float> ones(static_cast<size_t>(channels), 1.0f);
  const std::vector<float> zeros(static_cast<size_t>(channels), 0.0f);
  for (const auto& [suffix, values] : {std::pair{"scale", &ones}, std::pair{"B", &zeros}}) {
    onnx::NodeProto& constant =
        add_node(graph, "Constant", prefix + "/" + suffix, {}, prefix + "/" + suffix + "_output");
    onnx::AttributeProto* a = constant.add_attribute();
    a->set_name("value");
    a->set_type(onnx::AttributeProto::TENSOR);
    set_float_tensor(*a->mutable_t(), "", {channels}, values);
  }
  const std::string output = prefix + "/BatchNormalization_output";
  onnx::NodeProto& bn =
      add_node(graph, "BatchNormalization", prefix + "/BatchNormalization",
               {input, prefix + "/scale_output", prefix + "/B_output", mean, var}, output);
  add_float(bn, "epsilon", static_cast<float>(codegen::kBatchNormEps));
  add_float(bn, "momentum", 0.9f);
  return output;
}

void add_float_input(onnx::GraphProto& graph, const std::string& name) {
  onnx::ValueInfoProto* input = graph.add_input();
  input->set_name(name);
  input->mutable_type()->mutable_tensor_type()->set_elem_type(onnx::TensorProto::FLOAT);
}

}  // namespace

void set_float_tensor(onnx::TensorProto& proto, const std::string& name,
                      const std::vector<int64_t>& shape, const std::vector<float>* values) {
  proto.Clear();
  proto.set_name(name);
  proto.set_data_type(onnx::TensorProto::FLOAT);
  for (int64_t d : shape) proto.add_dims(d);
  if (values) {
    std::string raw(values->size() * sizeof(float), '\0');
    std::memcpy(raw.data(), values->data(), raw.size());  // little-endian hosts, as ONNX
    proto.set_raw_data(raw);
  }
}

onnx::ModelProto xfeat_backbone_model(const TensorMap* weights, const BackboneOptions& options) {
  onnx::ModelProto model = empty_model("xfeat_backbone");
  onnx::GraphProto& graph = *model.mutable_graph();
  add_float_input(graph, "image");
  // The real graph interleaves ReLU, pooling and adds; a chain of Convs is enough for the
  // reader, which only looks at Conv nodes and what consumes their outputs.
  std::string x = "image";
  int exporter_number = 1000;
  for (const codegen::LayerSpec& spec : codegen::backbone_layers()) {
    const std::string& layer = spec.name;
    const bool basic_layer = codegen::has_batchnorm(spec);
    const bool kept = basic_layer && options.batchnorm == BatchNormForm::kKept;
    const std::string source = codegen::weight_module(spec);
    // Plain convs keep their names in real exports; BasicLayer weights get exporter numbers.
    const bool canonical = options.canonical_names || !basic_layer;
    const std::string weight = canonical ? source + ".weight" : std::to_string(exporter_number++);
    const std::string bias = canonical ? source + ".bias" : std::to_string(exporter_number++);
    add_initializer(graph, weight, codegen::weight_shape(spec), lookup(weights, source + ".weight"));
    std::vector<std::string> inputs = {x, weight};
    if (!kept) {
      add_initializer(graph, bias, {spec.out_c}, lookup(weights, source + ".bias"));
      inputs.push_back(bias);
    }
    onnx::NodeProto& conv =
        add_node(graph, "Conv", "/" + layer + "/Conv", inputs, "/" + layer + "/Conv_output");
    add_ints(conv, "strides", {spec.stride, spec.stride});
    const int64_t pad = spec.kernel / 2;
    add_ints(conv, "pads", {pad, pad, pad, pad});
    add_ints(conv, "kernel_shape", {spec.kernel, spec.kernel});
    add_int(conv, "group", 1);
    x = conv.output(0);
    if (kept) {
      const std::string& bn = spec.bn_name;
      const std::string mean =
          options.canonical_names ? bn + ".running_mean" : std::to_string(exporter_number++);
      const std::string var =
          options.canonical_names ? bn + ".running_var" : std::to_string(exporter_number++);
      add_initializer(graph, mean, {spec.out_c}, lookup(weights, bn + ".running_mean"));
      add_initializer(graph, var, {spec.out_c}, lookup(weights, bn + ".running_var"));
      x = add_batchnorm(graph, "/" + bn, x, spec.out_c, mean, var);
    }
  }
  graph.add_output()->set_name(x);
  return model;
}

onnx::ModelProto xfeat_fine_matcher_model(const TensorMap* weights, LinearForm form) {
  onnx::ModelProto model = empty_model("xfeat_fine_matcher");
  onnx::GraphProto& graph = *model.mutable_graph();
  add_float_input(graph, "pairs");
  std::string x = "pairs";
  for (const codegen::LayerSpec& spec : codegen::fine_matcher_layers()) {
    const std::string weight = spec.name + ".weight";
    const std::string bias = spec.name + ".bias";
    const std::vector<float>* w = lookup(weights, weight);
    add_initializer(graph, bias, {spec.out_c}, lookup(weights, bias));
    if (form == LinearForm::kGemm) {
      add_initializer(graph, weight, codegen::weight_shape(spec), w);
      onnx::NodeProto& gemm = add_node(graph, "Gemm", "/" + spec.name + "/Gemm", {x, weight, bias},
                                       "/" + spec.name + "/Gemm_output");
      add_int(gemm, "transB", 1);
      x = gemm.output(0);
    } else {
      // MatMul wants [in,out]: the transpose of PyTorch's [out,in].
      std::vector<float> transposed;
      if (w) {
        transposed.resize(w->size());
        for (int64_t o = 0; o < spec.out_c; ++o) {
          for (int64_t i = 0; i < spec.in_c; ++i) {
            transposed[static_cast<size_t>(i * spec.out_c + o)] =
                (*w)[static_cast<size_t>(o * spec.in_c + i)];
          }
        }
      }
      add_initializer(graph, weight, {spec.in_c, spec.out_c},
                      w ? &transposed : nullptr);
      x = add_node(graph, "MatMul", "/" + spec.name + "/MatMul", {x, weight},
                   "/" + spec.name + "/MatMul_output")
              .output(0);
      x = add_node(graph, "Add", "/" + spec.name + "/Add", {x, bias},
                   "/" + spec.name + "/Add_output")
              .output(0);
    }
    if (codegen::has_batchnorm(spec)) {
      const std::string mean = spec.bn_name + ".running_mean";
      const std::string var = spec.bn_name + ".running_var";
      add_initializer(graph, mean, {spec.out_c}, lookup(weights, mean));
      add_initializer(graph, var, {spec.out_c}, lookup(weights, var));
      x = add_batchnorm(graph, "/" + spec.bn_name, x, spec.out_c, mean, var);
      x = add_node(graph, "Relu", "/" + spec.name + "/Relu", {x}, "/" + spec.name + "/Relu_output")
              .output(0);
    }
  }
  graph.add_output()->set_name(x);
  return model;
}

onnx::ModelProto single_conv_model(bool with_batchnorm) {
  onnx::ModelProto model = empty_model("single_conv");
  onnx::GraphProto& graph = *model.mutable_graph();
  add_float_input(graph, "image");
  const std::vector<float> weight(36, 0.25f);
  const std::vector<float> bias = {0.0f, 1.0f, -1.0f, 2.0f};
  add_initializer(graph, "block1.0.layer.0.weight", {4, 1, 3, 3}, &weight);
  std::vector<std::string> inputs = {"image", "block1.0.layer.0.weight"};
  if (!with_batchnorm) {
    add_initializer(graph, "block1.0.layer.0.bias", {4}, &bias);
    inputs.push_back("block1.0.layer.0.bias");
  }
  onnx::NodeProto& conv = add_node(graph, "Conv", "Conv_0", inputs, "conv");
  add_ints(conv, "strides", {1, 1});
  std::string x = "conv";
  if (with_batchnorm) {
    const std::vector<float> var = {1.0f, 2.0f, 3.0f, 4.0f};
    add_initializer(graph, "mean", {4}, &bias);
    add_initializer(graph, "var", {4}, &var);
    x = add_batchnorm(graph, "bn", x, 4, "mean", "var");
  }
  graph.add_output()->set_name(x);
  return model;
}

onnx::ModelProto single_gemm_model() {
  onnx::ModelProto model = empty_model("single_gemm");
  onnx::GraphProto& graph = *model.mutable_graph();
  add_float_input(graph, "pairs");
  const std::vector<float> weight(8, 0.5f);
  const std::vector<float> bias = {1.0f, -1.0f};
  add_initializer(graph, "w", {2, 4}, &weight);
  add_initializer(graph, "b", {2}, &bias);
  onnx::NodeProto& gemm = add_node(graph, "Gemm", "Gemm_0", {"pairs", "w", "b"}, "gemm");
  add_int(gemm, "transB", 1);
  const std::string out = add_batchnorm(graph, "bn", "gemm", 2, "b", "b");
  graph.add_output()->set_name(out);
  return model;
}

}  // namespace xfeat::fuzz
