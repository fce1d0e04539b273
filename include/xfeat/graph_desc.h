// What generated code tells the runtime about one fixed graph: sizes, the arena it needs, where
// its outputs live in that arena, and the function that runs it. Produced by xfeat-codegen.
#pragma once

#include <cstddef>
#include <cstdint>

namespace xfeat {

class ThreadPool;  // runtime/threads/thread_pool.h: run() splits each layer over its threads
struct GraphOp;
struct RunHooks;

// An fp32 CHW tensor at a fixed byte offset in the arena.
struct ArenaTensor {
  size_t offset;
  int c, h, w;
};

struct GraphDesc {
  const char* name;        // "xfeat_480x360"
  int frame_w, frame_h;    // the 8-bit grey frame the graph takes
  int net_w, net_h;        // network input after the /32 resize
  size_t arena_bytes;      // one arena, planned from buffer lifetimes
  size_t arena_alignment;  // the arena's base must be aligned to this
  ArenaTensor feats;            // 64 x h/8 x w/8, dense descriptors before normalisation
  ArenaTensor keypoint_logits;  // 65 x h/8 x w/8
  ArenaTensor reliability;      // 1 x h/8 x w/8, after sigmoid
  ArenaTensor heatmap;          // 1 x h x w, keypoint probability per pixel
  ArenaTensor descriptor_map;   // 64 x h/8 x w/8, L2-normalised per cell
  // Runs every op on `pool`'s threads (each layer split by output channels or rows; results do
  // not depend on the thread count). `hooks`: nullptr, or per-op callbacks for profiling.
  void (*run)(const uint8_t* frame, int stride_bytes, uint8_t* arena, ThreadPool& pool, const RunHooks* hooks);
  const char* weights_source;   // which file and hash the weights came from
  const char* isa;              // kernels run() calls: "generic", "neon" or "avx512" (codegen --isa)
  int op_count;                 // ops of run(), in execution order, described by ops[]
  const GraphOp* ops;
};

// One op of a generated graph, for reports (xfeat bench's per-layer times).
struct GraphOp {
  const char* name;    // the layer ("block1.0") or, for weightless ops, its output buffer
  const char* kind;    // "conv3x3s1+relu", "add", ...
  const char* kernel;  // the kernel function called ("f32_conv3x3s1p1__generic")
  int c, h, w;         // output shape
  long long macs;      // multiply-accumulates (0 for ops that are not convolutions)
  const char* split;   // how threads share it: "out_channels", "channels", "rows", "pixels", "elements",
                       // "blocks" (a 1-channel instance norm's passes), "tiles" (Winograd's 4x4
                       // output tiles), "none"
  int split_units;     // chunks it can make at most (threads beyond this wait at its barrier)
};

// Profiling: after_op(user, i) is called on the calling thread as soon as op i has finished on
// every thread (so the time between two calls is op i's). Off (nullptr) by default: a run then
// costs one untaken branch per op.
struct RunHooks {
  void (*after_op)(void* user, int op_index);
  void* user;
};

}  // namespace xfeat
