// What generated code tells the runtime about one fixed graph: sizes, the arena it needs, where
// its outputs live in that arena, and the function that runs it. Produced by xfeat-codegen.
#pragma once

#include <cstddef>
#include <cstdint>

namespace xfeat {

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
  void (*run)(const uint8_t* frame, int stride_bytes, uint8_t* arena);
  const char* weights_source;   // which file and hash the weights came from
};

}  // namespace xfeat
