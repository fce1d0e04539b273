// Lookups the ONNX layer mappers need on a parsed graph: constant tensors by name (initializers
// and Constant nodes alike, as exporters use both), the consumers of a value, attributes with
// their ONNX defaults, and a node's name for error messages.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "onnx/onnx_pb.h"

namespace xfeat::codegen {

class OnnxGraphView {
 public:
  // `label` names the file in errors. Throws CodegenError on duplicate initializer names.
  OnnxGraphView(const onnx::GraphProto& graph, std::string label);

  const onnx::GraphProto& graph() const { return graph_; }
  const std::string& label() const { return label_; }

  // The initializer or Constant-node tensor called `name`; nullptr if it is computed.
  const onnx::TensorProto* constant(const std::string& name) const;

  // Nodes whose first input is `value` (how Conv -> BatchNormalization chains are found).
  std::vector<const onnx::NodeProto*> first_input_consumers(const std::string& value) const;

  // "Conv node 'Conv_4'" or, for unnamed nodes, "Conv node #4".
  std::string describe(const onnx::NodeProto& node) const;

 private:
  const onnx::GraphProto& graph_;
  std::string label_;
  std::map<std::string, const onnx::TensorProto*> constants_;
  std::map<std::string, std::vector<const onnx::NodeProto*>> consumers_;
  std::map<const onnx::NodeProto*, int> node_index_;
};

const onnx::AttributeProto* find_attribute(const onnx::NodeProto& node, const std::string& name);
int64_t int_attribute(const onnx::NodeProto& node, const std::string& name, int64_t fallback);
float float_attribute(const onnx::NodeProto& node, const std::string& name, float fallback);
std::vector<int64_t> ints_attribute(const onnx::NodeProto& node, const std::string& name);

// Optional inputs are either absent or spelled "": both mean "not given".
bool has_input(const onnx::NodeProto& node, int index);

}  // namespace xfeat::codegen
