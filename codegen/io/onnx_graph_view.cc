#include "codegen/io/onnx_graph_view.h"

#include "codegen/codegen_error.h"

namespace xfeat::codegen {

OnnxGraphView::OnnxGraphView(const onnx::GraphProto& graph, std::string label)
    : graph_(graph), label_(std::move(label)) {
  for (const onnx::TensorProto& init : graph_.initializer()) {
    if (!constants_.emplace(init.name(), &init).second) {
      throw CodegenError(label_ + ": ONNX initializer '" + init.name() + "' is defined twice");
    }
  }
  for (int i = 0; i < graph_.node_size(); ++i) {
    const onnx::NodeProto& node = graph_.node(i);
    node_index_[&node] = i;
    if (node.input_size() > 0) consumers_[node.input(0)].push_back(&node);
    if (node.op_type() == "Constant" && node.output_size() == 1) {
      const onnx::AttributeProto* value = find_attribute(node, "value");
      // Valid models never reuse a name; if one does, the initializer (seen first) is kept.
      if (value && value->has_t()) constants_.emplace(node.output(0), &value->t());
    }
  }
}

const onnx::TensorProto* OnnxGraphView::constant(const std::string& name) const {
  auto it = constants_.find(name);
  return it == constants_.end() ? nullptr : it->second;
}

std::vector<const onnx::NodeProto*> OnnxGraphView::first_input_consumers(
    const std::string& value) const {
  auto it = consumers_.find(value);
  return it == consumers_.end() ? std::vector<const onnx::NodeProto*>{} : it->second;
}

std::string OnnxGraphView::describe(const onnx::NodeProto& node) const {
  std::string text = node.op_type() + " node ";
  if (!node.name().empty()) return text + "'" + node.name() + "'";
  auto it = node_index_.find(&node);
  return text + "#" + (it == node_index_.end() ? std::string("?") : std::to_string(it->second));
}

const onnx::AttributeProto* find_attribute(const onnx::NodeProto& node, const std::string& name) {
  for (const onnx::AttributeProto& attribute : node.attribute()) {
    if (attribute.name() == name) return &attribute;
  }
  return nullptr;
}

int64_t int_attribute(const onnx::NodeProto& node, const std::string& name, int64_t fallback) {
  const onnx::AttributeProto* attribute = find_attribute(node, name);
  return attribute && attribute->has_i() ? attribute->i() : fallback;
}

float float_attribute(const onnx::NodeProto& node, const std::string& name, float fallback) {
  const onnx::AttributeProto* attribute = find_attribute(node, name);
  return attribute && attribute->has_f() ? attribute->f() : fallback;
}

std::vector<int64_t> ints_attribute(const onnx::NodeProto& node, const std::string& name) {
  const onnx::AttributeProto* attribute = find_attribute(node, name);
  if (!attribute) return {};
  return std::vector<int64_t>(attribute->ints().begin(), attribute->ints().end());
}

bool has_input(const onnx::NodeProto& node, int index) {
  return node.input_size() > index && !node.input(index).empty();
}

}  // namespace xfeat::codegen
