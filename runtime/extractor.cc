#include "xfeat/extractor.h"

#include <new>
#include <system_error>

#include "runtime/kernels/isa_support.h"
#include "runtime/postprocess/sparse_keypoints.h"
#include "runtime/threads/thread_pool.h"

namespace xfeat {

struct Extractor::Parts {
  Parts(const GraphDesc& graph, const ExtractorOptions& options)
      : pool(options.threads > 0 ? options.threads : ThreadPool::hardware_threads()),
        selector(graph.net_w, graph.net_h, options.capacity, &pool) {}
  ThreadPool pool;  // the graph's layers and the keypoint selection share it
  SparseKeypointSelector selector;
};

void Extractor::AlignedFree::operator()(uint8_t* p) const {
  ::operator delete[](p, std::align_val_t(64));
}

Extractor::Extractor(const GraphDesc& graph, ExtractorOptions options) : graph_(graph), options_(options) {
  static_assert(alignof(std::max_align_t) <= 64, "arena alignment");
  owned_arena_.reset(static_cast<uint8_t*>(::operator new[](graph.arena_bytes, std::align_val_t(64), std::nothrow)));
  arena_ = owned_arena_.get();
  if (!arena_) {
    init_status_ = Status::error("cannot allocate the %zu-byte arena of graph %s", graph.arena_bytes, graph.name);
    return;
  }
  init(options);
}

Extractor::Extractor(const GraphDesc& graph, void* arena, size_t arena_bytes, ExtractorOptions options)
    : graph_(graph), options_(options), arena_(static_cast<uint8_t*>(arena)) {
  const size_t alignment = graph.arena_alignment > 0 ? graph.arena_alignment : 1;
  if (!arena)
    init_status_ = Status::error("no arena given (graph %s needs %zu bytes)", graph.name, graph.arena_bytes);
  else if (arena_bytes < graph.arena_bytes)
    init_status_ = Status::error("arena of %zu bytes is too small: graph %s needs %zu bytes", arena_bytes,
                                 graph.name, graph.arena_bytes);
  else if (reinterpret_cast<uintptr_t>(arena) % alignment != 0)
    init_status_ = Status::error("arena at %p is not aligned to the %zu bytes graph %s needs", arena, alignment,
                                 graph.name);
  else
    init(options);
}

void Extractor::init(ExtractorOptions options) {
  if (options.capacity < 1) {
    init_status_ = Status::error("keypoint capacity %d is below 1", options.capacity);
    return;
  }
  // A guest in someone else's program reports failures, it does not throw them.
  try {
    parts_ = std::make_unique<Parts>(graph_, options);
  } catch (const std::bad_alloc&) {
    init_status_ = Status::error("cannot allocate the keypoint selection for %d keypoints", options.capacity);
    return;
  } catch (const std::system_error& e) {
    init_status_ = Status::error("cannot start the extractor's threads: %s", e.what());
    return;
  }
  if (parts_->selector.capacity() == 0) {
    init_status_ = Status::error("cannot allocate the keypoint selection for %d keypoints", options.capacity);
    return;
  }
  init_status_ = kernels::check_cpu_runs_graph(graph_.name, graph_.isa);
}

Extractor::~Extractor() = default;

size_t Extractor::scratch_bytes() const { return parts_ ? parts_->selector.scratch_bytes() : 0; }
ThreadPool& Extractor::pool() { return parts_->pool; }
int Extractor::threads() const { return parts_ ? parts_->pool.threads() : 0; }

Status Extractor::extract(const image::GrayView& frame, Features& out) {
  if (frame.width != graph_.frame_w || frame.height != graph_.frame_h)
    return Status::error("frame is %dx%d, but this extractor's graph (%s) takes %dx%d frames; resize first "
                         "(image::resize_area_u8)",
                         frame.width, frame.height, graph_.name, graph_.frame_w, graph_.frame_h);
  if (frame.stride_bytes < frame.width)
    return Status::error("frame stride %d is below its width %d", frame.stride_bytes, frame.width);
  return extract(frame.data, frame.stride_bytes, out);
}

Status Extractor::extract(const uint8_t* gray, int stride_bytes, Features& out) {
  if (!init_status_) return init_status_;
  if (!gray) return Status::error("no frame data");
  SparseKeypointSelector& selector = parts_->selector;
  if (options_.top_k < 1 || options_.top_k > selector.capacity())
    return Status::error("top_k %d is outside 1..%d (the capacity, ExtractorOptions::capacity)", options_.top_k,
                         selector.capacity());
  if (out.capacity() < options_.top_k)
    return Status::error("Features capacity %d is below top_k %d", out.capacity(), options_.top_k);

  graph_.run(gray, stride_bytes, arena_, parts_->pool, hooks_);

  SparseMaps maps{dense(graph_.heatmap), dense(graph_.reliability), dense(graph_.descriptor_map), graph_.net_w,
                  graph_.net_h};
  // Frame pixels per network pixel, computed in double and rounded once, as the reference does.
  const float scale_x = static_cast<float>(static_cast<double>(graph_.frame_w) / graph_.net_w);
  const float scale_y = static_cast<float>(static_cast<double>(graph_.frame_h) / graph_.net_h);
  out.count = selector.select(maps, options_.detection_threshold, options_.top_k, scale_x, scale_y, out.xy.data(),
                              out.scores.data(), out.descriptors.data());
  return Status::ok();
}

}  // namespace xfeat
