// XFeat*'s per-frame half (XFeatReference.detect_and_compute_dense): the frame through both dense
// graphs (scales 0.6 and 1.3), the int(top_k * 0.2) resp. int(top_k * 0.8) most reliable 1/8 cells
// of each, their positions in frame pixels and their raw descriptors. The arena (one, sized for
// the larger graph: the scales run one after the other) and all scratch are reserved when it is
// built; extract() never touches the heap.
//
//   xfeat::DenseExtractor extractor(xfeat::model::default_star_model());
//   xfeat::DenseFeatures points(extractor.capacity());
//   xfeat::Status s = extractor.extract(frame, &points);   // frame: GrayView of 480x360
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "runtime/dense_graph_desc.h"
#include "xfeat/gray_image.h"
#include "runtime/star/dense_features.h"
#include "xfeat/status.h"
#include "runtime/threads/thread_pool.h"

namespace xfeat {

class DenseExtractor {
 public:
  static constexpr int kLevels = 2;  // 0: the downscaled graph, 1: the upscaled one

  // `top_k` as match_star's; the capacity is fixed here. `threads`: each layer is split over
  // this many (the calling thread included; 0: all cores), created here; results do not depend
  // on it. A model without dense graphs, or whose graphs take different frame sizes, gives an
  // extractor whose extract() reports the error.
  explicit DenseExtractor(const StarModelDesc& model, int top_k = kStarTopK, int threads = 0);
  ~DenseExtractor();
  DenseExtractor(const DenseExtractor&) = delete;
  DenseExtractor& operator=(const DenseExtractor&) = delete;

  // Frame of exactly the graphs' size; `out` needs capacity() points.
  Status extract(const image::GrayView& frame, DenseFeatures* out);

  // Points per frame at most: per level min(cells, its share of top_k).
  int capacity() const { return level_k_[0] + level_k_[1]; }
  int frame_width() const { return graphs_[0] ? graphs_[0]->frame_w : 0; }
  int frame_height() const { return graphs_[0] ? graphs_[0]->frame_h : 0; }
  const DenseGraphDesc& graph(int level) const { return *graphs_[level]; }
  size_t arena_bytes() const { return arena_bytes_; }
  // The extractor's threads, for sharing with the StarMatcher of the same pipeline.
  ThreadPool& pool() { return pool_; }

  // Runs one level's graph alone; its dense outputs are then readable with dense() until the
  // next run_level() or extract() (for tests and tools; extract() overwrites them).
  Status run_level(int level, const image::GrayView& frame);
  const float* dense(const ArenaTensor& tensor) const {
    return reinterpret_cast<const float*>(arena_.get() + tensor.offset);
  }

 private:
  struct AlignedFree {
    void operator()(uint8_t* p) const;
  };

  Status check(const image::GrayView& frame) const;
  // Appends the level's top cells to `out` from its graph's outputs in the arena.
  void collect(int level, DenseFeatures* out);

  const DenseGraphDesc* graphs_[kLevels];
  Status model_status_;
  int level_k_[kLevels] = {0, 0};  // cells kept per level
  size_t arena_bytes_ = 0;
  std::unique_ptr<uint8_t[], AlignedFree> arena_;
  std::vector<int> order_;  // [max cells] top-k scratch
  ThreadPool pool_;
};

}  // namespace xfeat
