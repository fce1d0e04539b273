// The fixed graph for one frame size: buffers with shapes and lifetimes, and ops in execution
// order. It is what the arena planner places and what the emitter turns into kernel calls.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace xfeat::codegen {

enum class OpKind {
  kU8ToF32,          // frame (uint8, outside the arena) / 255
  kResizeBilinear,   // align_corners=False, to the output buffer's size
  kResizeBilinearScaled,  // align_corners=False, F.interpolate(scale_factor=Op::scale_factor)
  kInstanceNorm,
  kConv3x3s1,
  kConv3x3s2,
  kConv1x1,
  kAvgPool4,
  kAdd,
  kSigmoid,
  kSpaceToDepth8,
  kSoftmaxHeatmap8,
  kL2NormChannels,
  kLinear,  // fully connected over a batch of rows: XFeat*'s fine_matcher MLP, not in these graphs
};

const char* op_name(OpKind kind);  // from the kernel configuration table (codegen/configs/kernel_config.cc)

struct Buffer {
  std::string name;
  int c = 0, h = 0, w = 0;  // fp32 planes
  int first_op = 0;          // op that writes it
  int last_op = 0;           // last op that reads it (outputs: the last op of the graph)
  bool graph_output = false;
  size_t offset = 0;         // bytes into the arena, set by the planner
  size_t bytes() const { return static_cast<size_t>(c) * h * w * sizeof(float); }
};

constexpr int kFrameInput = -1;  // input id of the camera frame, which is not in the arena

struct Op {
  OpKind kind;
  std::string layer;        // weighted layer name ("block1.0"), empty for weightless ops
  std::vector<int> inputs;  // buffer ids, or kFrameInput
  int output = 0;
  bool relu = false;
  int64_t macs = 0;
  double scale_factor = 0.0;  // kResizeBilinearScaled: the source reads at ratio float(1 / scale_factor)
  int scratch = -1;           // buffer of its kernel's arena scratch (add_kernel_scratch), or -1
};

struct Graph {
  int frame_w = 0, frame_h = 0;  // the uint8 frame the graph is called with
  int net_w = 0, net_h = 0;      // the network's input after the /32 resize
  // Dense (XFeat*) graphs resize the frame by input_scale to scaled_w x scaled_h first; sparse
  // graphs have input_scale 0 and take the frame to the /32 resize directly.
  double input_scale = 0.0;
  int scaled_w = 0, scaled_h = 0;
  std::vector<Buffer> buffers;
  std::vector<Op> ops;
  // Buffers the runtime reads after the graph has run.
  int feats = -1, keypoint_logits = -1, reliability = -1, heatmap = -1, descriptor_map = -1;
};

// XFeat's sparse-extraction graph: backbone, heads, heatmap and normalised descriptor map.
// The network size is the frame size rounded down to multiples of 32, as published.
Graph build_xfeat_graph(int frame_w, int frame_h);

// Sum of the bytes of all buffers live during each op, maximised over ops: the lower bound any
// placement of these buffers must reach.
size_t peak_live_bytes(const Graph& graph);

}  // namespace xfeat::codegen
