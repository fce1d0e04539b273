#include "xfeat/extractor.h"

#include <new>

#include "runtime/kernels/isa_support.h"

namespace xfeat {

void Extractor::AlignedFree::operator()(uint8_t* p) const {
  ::operator delete[](p, std::align_val_t(64));
}

Extractor::Extractor(const GraphDesc& graph, ExtractorOptions options)
    : graph_(graph),
      options_(options),
      arena_(static_cast<uint8_t*>(::operator new[](graph.arena_bytes, std::align_val_t(64)))),
      selector_(graph.net_w, graph.net_h, kDefaultTopK),
      pool_(options.threads > 0 ? options.threads : ThreadPool::hardware_threads()),
      isa_status_(kernels::check_cpu_runs_graph(graph.name, graph.isa)) {
  static_assert(alignof(std::max_align_t) <= 64, "arena alignment");
}

Extractor::~Extractor() = default;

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
  if (!isa_status_) return isa_status_;
  if (!gray) return Status::error("no frame data");
  if (options_.top_k < 1 || options_.top_k > selector_.capacity())
    return Status::error("top_k %d is outside 1..%d (the capacity fixed at build time)", options_.top_k,
                         selector_.capacity());
  if (out.capacity() < options_.top_k)
    return Status::error("Features capacity %d is below top_k %d", out.capacity(), options_.top_k);

  graph_.run(gray, stride_bytes, arena_.get(), pool_, hooks_);

  SparseMaps maps{dense(graph_.heatmap), dense(graph_.reliability), dense(graph_.descriptor_map), graph_.net_w,
                  graph_.net_h};
  // Frame pixels per network pixel, computed in double and rounded once, as the reference does.
  const float scale_x = static_cast<float>(static_cast<double>(graph_.frame_w) / graph_.net_w);
  const float scale_y = static_cast<float>(static_cast<double>(graph_.frame_h) / graph_.net_h);
  out.count = selector_.select(maps, options_.detection_threshold, options_.top_k, scale_x, scale_y, out.xy.data(),
                               out.scores.data(), out.descriptors.data());
  return Status::ok();
}

}  // namespace xfeat
