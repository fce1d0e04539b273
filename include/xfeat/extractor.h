// The XFeat sparse extractor: one generated graph, its arena and the keypoint selection, all
// reserved when it is built; extract() then runs without touching the heap.
//
//   xfeat::Extractor extractor(xfeat::model::default_graph());
//   if (!extractor.initialization_status()) fail(extractor.initialization_status().message());
//   xfeat::Features features;                       // capacity kDefaultTopK
//   xfeat::Status s = extractor.extract(frame, features);   // frame: GrayView of 480x360
//
// As a guest in a program that owns its memory (TensorFlow Lite Micro's way), the arena can be
// the caller's: at least graph.arena_bytes (xfeat_model.h: model::kDefaultArenaBytes), aligned
// to graph.arena_alignment (model::kArenaAlignment), and outliving the extractor:
//
//   alignas(xfeat::model::kArenaAlignment) static uint8_t arena[xfeat::model::kDefaultArenaBytes];
//   xfeat::Extractor extractor(xfeat::model::default_graph(), arena, sizeof arena);
//
// Construction never throws: what went wrong (an arena too small or misaligned, a graph for
// kernels this CPU lacks, no memory) is initialization_status(), and every extract() returns it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "xfeat/features.h"
#include "xfeat/graph_desc.h"
#include "xfeat/gray_image.h"
#include "xfeat/status.h"

namespace xfeat {

struct ExtractorOptions {
  int top_k = kDefaultTopK;              // keypoints kept per frame, at most `capacity`
  int capacity = kDefaultTopK;           // keypoint storage reserved at construction
  float detection_threshold = 0.05f;     // heatmap probability a keypoint must exceed
  // Threads each layer is split over (the calling thread included), created with the extractor;
  // 0: all cores (std::thread::hardware_concurrency). Results do not depend on it.
  int threads = 0;
};

class Extractor {
 public:
  // Allocates the arena itself.
  explicit Extractor(const GraphDesc& graph, ExtractorOptions options = {});
  // Runs in the caller's `arena` of `arena_bytes` (see above); allocates no arena.
  Extractor(const GraphDesc& graph, void* arena, size_t arena_bytes, ExtractorOptions options = {});
  ~Extractor();
  Extractor(const Extractor&) = delete;
  Extractor& operator=(const Extractor&) = delete;

  // Ok, or why this extractor cannot run (then extract() returns the same error).
  const Status& initialization_status() const { return init_status_; }

  // Frame of exactly the graph's size (frame_width() x frame_height()); other sizes are an error
  // (resize with image::resize_area_u8 first).
  Status extract(const image::GrayView& frame, Features& out);
  // The same for a frame known to be of the graph's size, rows `stride_bytes` apart.
  Status extract(const uint8_t* gray, int stride_bytes, Features& out);

  int frame_width() const { return graph_.frame_w; }
  int frame_height() const { return graph_.frame_h; }
  const GraphDesc& graph() const { return graph_; }
  const ExtractorOptions& options() const { return options_; }
  size_t arena_bytes() const { return graph_.arena_bytes; }
  bool owns_arena() const { return owned_arena_ != nullptr; }
  size_t scratch_bytes() const;  // keypoint selection's scratch
  int threads() const;
  // The threads the graph runs on, e.g. for the matcher between two extractions.
  ThreadPool& pool();

  // Profiling: per-op callbacks for every following extract() (nullptr: off, the default). The
  // hooks must outlive their use; graph().ops describes the ops they are called for.
  void set_run_hooks(const RunHooks* hooks) { hooks_ = hooks; }

  // Dense outputs of the last extract(), valid until the next one: views into the arena.
  const float* dense(const ArenaTensor& tensor) const {
    return reinterpret_cast<const float*>(arena_ + tensor.offset);
  }

 private:
  struct AlignedFree {
    void operator()(uint8_t* p) const;
  };
  struct Parts;  // keypoint selection and thread pool (private headers)

  void init(ExtractorOptions options);

  const GraphDesc& graph_;
  ExtractorOptions options_;
  std::unique_ptr<uint8_t[], AlignedFree> owned_arena_;
  uint8_t* arena_ = nullptr;  // owned_arena_ or the caller's
  std::unique_ptr<Parts> parts_;
  Status init_status_;
  const RunHooks* hooks_ = nullptr;
};

}  // namespace xfeat
