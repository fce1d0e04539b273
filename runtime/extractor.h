// The XFeat sparse extractor: one generated graph, its arena and the keypoint selection, all
// reserved when it is built; extract() then runs without touching the heap.
//
//   xfeat::Extractor extractor(xfeat::model::default_graph());
//   xfeat::Features features;                       // capacity kDefaultTopK
//   xfeat::Status s = extractor.extract(frame, features);   // frame: GrayView of 480x360
#pragma once

#include <cstdint>
#include <memory>

#include "runtime/features.h"
#include "runtime/graph_desc.h"
#include "runtime/image/gray_image.h"
#include "runtime/postprocess/sparse_keypoints.h"
#include "runtime/status.h"
#include "runtime/threads/thread_pool.h"

namespace xfeat {

struct ExtractorOptions {
  int top_k = kDefaultTopK;              // keypoints kept per frame, at most the capacity
  float detection_threshold = 0.05f;     // heatmap probability a keypoint must exceed
  // Threads each layer is split over (the calling thread included), created with the extractor;
  // 0: all cores (std::thread::hardware_concurrency). Results do not depend on it.
  int threads = 0;
};

class Extractor {
 public:
  explicit Extractor(const GraphDesc& graph, ExtractorOptions options = {});
  ~Extractor();
  Extractor(const Extractor&) = delete;
  Extractor& operator=(const Extractor&) = delete;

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
  size_t scratch_bytes() const { return selector_.scratch_bytes(); }
  int threads() const { return pool_.threads(); }
  // The threads the graph runs on, e.g. for the matcher between two extractions.
  ThreadPool& pool() { return pool_; }

  // Profiling: per-op callbacks for every following extract() (nullptr: off, the default). The
  // hooks must outlive their use; graph().ops describes the ops they are called for.
  void set_run_hooks(const RunHooks* hooks) { hooks_ = hooks; }

  // Dense outputs of the last extract(), valid until the next one: views into the arena.
  const float* dense(const ArenaTensor& tensor) const {
    return reinterpret_cast<const float*>(arena_.get() + tensor.offset);
  }

 private:
  struct AlignedFree {
    void operator()(uint8_t* p) const;
  };

  const GraphDesc& graph_;
  ExtractorOptions options_;
  std::unique_ptr<uint8_t[], AlignedFree> arena_;
  SparseKeypointSelector selector_;
  ThreadPool pool_;
  Status isa_status_;  // the graph's kernels run on this CPU, or why not
  const RunHooks* hooks_ = nullptr;
};

}  // namespace xfeat
