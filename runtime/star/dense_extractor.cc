#include "runtime/star/dense_extractor.h"

#include <algorithm>
#include <new>

#include "runtime/kernels/isa_support.h"
#include "runtime/postprocess/top_k.h"

namespace xfeat {
namespace {

// detect_and_compute_dense's split of top_k between its two scales: int(top_k * 0.2), int(top_k * 0.8).
constexpr double kLevelShare[DenseExtractor::kLevels] = {0.2, 0.8};
constexpr int kCellSize = 8;  // the dense maps are at 1/8 of the network input

int cells_of(const DenseGraphDesc& g) { return g.reliability.h * g.reliability.w; }

Status validate(const StarModelDesc& model) {
  if (!model.downscaled || !model.upscaled) return Status::error("XFeat*: the model has no dense graphs");
  const DenseGraphDesc& a = *model.downscaled;
  const DenseGraphDesc& b = *model.upscaled;
  if (a.frame_w != b.frame_w || a.frame_h != b.frame_h)
    return Status::error("XFeat*: dense graphs %s and %s take different frame sizes", a.name, b.name);
  for (const DenseGraphDesc* g : {&a, &b}) {
    const Status isa = kernels::check_cpu_runs_graph(g->name, g->isa);
    if (!isa) return isa;
  }
  for (const DenseGraphDesc* g : {&a, &b})
    if (g->feats.c != kDescriptorDim || g->feats.h != g->reliability.h || g->feats.w != g->reliability.w)
      return Status::error("XFeat*: dense graph %s has %dx%dx%d feats for a %dx%d reliability map", g->name,
                           g->feats.c, g->feats.h, g->feats.w, g->reliability.h, g->reliability.w);
  return Status::ok();
}

}  // namespace

void DenseExtractor::AlignedFree::operator()(uint8_t* p) const {
  ::operator delete[](p, std::align_val_t(64));
}

DenseExtractor::DenseExtractor(const StarModelDesc& model, int top_k, int threads)
    : graphs_{model.downscaled, model.upscaled},
      model_status_(validate(model)),
      pool_(threads > 0 ? threads : ThreadPool::hardware_threads()) {
  if (!model_status_) {
    graphs_[0] = graphs_[1] = nullptr;
    return;
  }
  int max_cells = 0;
  size_t alignment = 64;
  for (int level = 0; level < kLevels; ++level) {
    const DenseGraphDesc& g = *graphs_[level];
    const int share = static_cast<int>(std::max(top_k, 0) * kLevelShare[level]);  // Python's int(top_k * 0.2)
    level_k_[level] = std::min(cells_of(g), share);
    max_cells = std::max(max_cells, cells_of(g));
    arena_bytes_ = std::max(arena_bytes_, g.arena_bytes);
    alignment = std::max(alignment, g.arena_alignment);
  }
  if (alignment > 64) {
    model_status_ = Status::error("XFeat*: dense graphs need %zu-byte arena alignment, 64 supported", alignment);
    return;
  }
  arena_.reset(static_cast<uint8_t*>(::operator new[](arena_bytes_, std::align_val_t(64))));
  order_.resize(max_cells);
}

DenseExtractor::~DenseExtractor() = default;

Status DenseExtractor::check(const image::GrayView& frame) const {
  if (!model_status_) return model_status_;
  if (!frame.data) return Status::error("no frame data");
  if (frame.width != frame_width() || frame.height != frame_height())
    return Status::error("frame is %dx%d, but the XFeat* graphs (%s) take %dx%d frames; resize first "
                         "(image::resize_area_u8)",
                         frame.width, frame.height, graphs_[0]->name, frame_width(), frame_height());
  if (frame.stride_bytes < frame.width)
    return Status::error("frame stride %d is below its width %d", frame.stride_bytes, frame.width);
  return Status::ok();
}

Status DenseExtractor::run_level(int level, const image::GrayView& frame) {
  Status s = check(frame);
  if (!s) return s;
  if (level < 0 || level >= kLevels) return Status::error("XFeat*: no dense level %d", level);
  graphs_[level]->run(frame.data, frame.stride_bytes, arena_.get(), pool_, nullptr);
  return Status::ok();
}

Status DenseExtractor::extract(const image::GrayView& frame, DenseFeatures* out) {
  if (!out) return Status::error("DenseExtractor::extract: no output");
  out->count = 0;
  Status s = check(frame);
  if (!s) return s;
  if (out->capacity() < capacity())
    return Status::error("DenseFeatures capacity %d is below the extractor's %d points", out->capacity(), capacity());
  for (int level = 0; level < kLevels; ++level) {
    graphs_[level]->run(frame.data, frame.stride_bytes, arena_.get(), pool_, nullptr);
    collect(level, out);
  }
  return Status::ok();
}

// XFeatReference._dense: torch.topk of the flattened reliability (values descending; equal values
// by ascending cell index here, where torch's order is unspecified: at 480x360 every cell is kept,
// so ties only reorder points), then per cell xy * 8 * (rw, rh) and, in detect_and_compute_dense,
// p / s, each a float32 operation as in torch.
void DenseExtractor::collect(int level, DenseFeatures* out) {
  const DenseGraphDesc& g = *graphs_[level];
  const int w = g.reliability.w;
  const int cells = cells_of(g);
  const float* reliability = dense(g.reliability);
  const float* feats = dense(g.feats);
  const int n = select_top_k(reliability, cells, level_k_[level], order_.data());
  for (int k = 0; k < n; ++k) {
    const int cell = order_[k];
    const int j = out->count + k;
    const float x = static_cast<float>((cell % w) * kCellSize) * g.resize_ratio_x;
    const float y = static_cast<float>((cell / w) * kCellSize) * g.resize_ratio_y;
    out->xy[2 * j] = x / g.scale;
    out->xy[2 * j + 1] = y / g.scale;
    out->inv_scale[j] = g.inv_scale;
    float* d = out->descriptors.data() + static_cast<size_t>(j) * kDescriptorDim;
    for (int c = 0; c < kDescriptorDim; ++c) d[c] = feats[static_cast<size_t>(c) * cells + cell];
  }
  out->count += n;
}

}  // namespace xfeat
