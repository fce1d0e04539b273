// Which graph node carries which XFeat layer. Exports mostly lose the layer names, so nodes are
// matched by order, and by name where the export kept one:
//   - every candidate names its layer: map by name (the graph may list them in any order);
//   - otherwise map the i-th candidate onto the i-th layer, checking that any name it carries
//     is the layer at that position.
// Every layer must be matched exactly once with an equal signature (weight shape, stride...);
// otherwise CodegenError lists what is missing or misplaced, e.g.
//   "x.onnx: ONNX graph has 26 Conv nodes, XFeat needs 27: missing keypoint_head.3 [65,64,1,1] s1"
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace xfeat::codegen {

struct ExpectedLayer {
  std::string name;       // "block1.0"
  std::string signature;  // "[4,1,3,3] s1": what a matching node must show
};

struct LayerCandidate {
  std::string description;  // "Conv node 'Conv_4'"
  std::string signature;    // same format as ExpectedLayer::signature
  std::string named_layer;  // layer its tensor names point at, "" when they name none
  std::string named_by;     // the tensor name that did, for messages
};

struct AssignmentContext {
  std::string label;  // the file
  std::string nodes;  // "Conv nodes"
  std::string model;  // "XFeat"
};

// Index into `candidates` for each expected layer, in the order of `expected`.
std::vector<size_t> assign_layers(const std::vector<ExpectedLayer>& expected,
                                  const std::vector<LayerCandidate>& candidates,
                                  const AssignmentContext& context);

}  // namespace xfeat::codegen
