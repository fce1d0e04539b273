// What generated code tells the runtime about semi-dense XFeat* (detect_and_compute_dense and
// match_star in ../shared/tools/xfeat_reference.py): one fixed graph per image scale that stops at
// the dense descriptors and reliability, and the fine_matcher MLP. Produced by xfeat-codegen.
#pragma once

#include <cstddef>
#include <cstdint>

#include "xfeat/graph_desc.h"
#include "runtime/kernels/weight_layout.h"

namespace xfeat {

// One scale of the dense pyramid: frame -> F.interpolate(scale_factor) -> /32 resize -> backbone.
struct DenseGraphDesc {
  const char* name;           // "xfeat_dense_480x360_s0_6"
  int frame_w, frame_h;       // the 8-bit grey frame the graph takes
  int scaled_w, scaled_h;     // floor(frame * scale), F.interpolate's output size
  int net_w, net_h;           // network input: the scaled image rounded down to multiples of 32
  // The published factor, rounded to float: positions are divided by it (torch's float32 `p / s`)
  // and refinement offsets multiplied by inv_scale = float(1 / scale) (its `torch.full(1 / s)`).
  float scale, inv_scale;
  // resize32's (W / _W, H / _H) rounded to float: cell corners (x * 8, y * 8) times these give
  // positions in the scaled image, as `xy * torch.tensor([rw, rh])`.
  float resize_ratio_x, resize_ratio_y;
  size_t arena_bytes;      // one arena, planned from buffer lifetimes
  size_t arena_alignment;  // the arena's base must be aligned to this
  ArenaTensor feats;        // 64 x net_h/8 x net_w/8, dense descriptors before normalisation
  ArenaTensor reliability;  // 1 x net_h/8 x net_w/8, after sigmoid
  // As GraphDesc::run: every op split over `pool`'s threads (results do not depend on the thread
  // count); `hooks`: nullptr, or per-op callbacks.
  void (*run)(const uint8_t* frame, int stride_bytes, uint8_t* arena, ThreadPool& pool, const RunHooks* hooks);
  const char* weights_source;
  const char* isa;  // as GraphDesc::isa
};

// One Linear (+ folded BatchNorm1d, + ReLU) of the fine_matcher, for tests and reports; `run`
// is what the runtime calls.
struct LinearLayerDesc {
  int in_dim, out_dim;
  // Packed for the build's linear kernel (codegen/emit/kernel_selection.h): read W[o][i] with
  // kernels::packed_linear_weight(layout, out_dim, in_dim, weights, o, i).
  kernels::WeightLayout layout;
  const float* weights;
  const float* bias;  // [out_dim] (padded to the layout's block)
  bool relu;
};

// The match-refinement MLP, 128-512-512-512-512-64: concatenated coarse descriptors of a match in,
// 64 logits of the 8x8 offset grid out.
struct FineMatcherDesc {
  static constexpr int kMaxLayers = 5;
  bool available;      // false when the weights had no fine_matcher (XFeat* cannot run)
  int input_dim;       // 128
  int output_dim;      // 64
  int hidden_dim;      // 512: the widest activation, the size of each scratch row
  int layer_count;
  LinearLayerDesc layers[kMaxLayers];
  // rows x input_dim in, rows x output_dim out; ping and pong hold rows x hidden_dim floats each
  // and may be the caller's scratch; none of the four may overlap. Rows are split over `pool`'s
  // threads (results do not depend on the thread count).
  void (*run)(int rows, const float* in, float* ping, float* pong, float* out, ThreadPool& pool);
};

// The three generated pieces XFeat* needs for one frame size.
struct StarModelDesc {
  const DenseGraphDesc* downscaled;  // s1 = 0.6: int(top_k * 0.2) cells, first in the point list
  const DenseGraphDesc* upscaled;    // s2 = 1.3: int(top_k * 0.8) cells
  const FineMatcherDesc* fine_matcher;
};

}  // namespace xfeat
