#include "runtime/postprocess/sparse_keypoints.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <new>

#include "runtime/postprocess/grid_sample.h"
#include "runtime/postprocess/peak_candidates.h"
#include "runtime/postprocess/top_k.h"
#include "runtime/threads/thread_pool.h"
#if XFEAT_POSTPROCESS_NEON
#include "runtime/postprocess/arm/grid_sample_neon.h"
#endif

namespace xfeat {

namespace {

// A cell's 64 probabilities sum to less than 1 (the dustbin takes the rest), so at most 19 of
// them exceed the 0.05 threshold: 20 per cell always suffices for the published settings.
constexpr int kMaxCandidatesPerCell = 20;

// Range sizes of the threads' shares of the descriptor map's cells and of the keypoints: 16 cells
// or keypoints, so no two threads write one 64-byte line of the outputs (xy: 8 bytes a keypoint).
constexpr int kCellGrain = 16;
constexpr int kKeypointGrain = 16;

// The descriptor sampler, fixed at compile time: NEON in aarch64 builds (runtime/postprocess/
// CMakeLists.txt), the scalar specification elsewhere; the same bits either way.
#if XFEAT_POSTPROCESS_NEON
constexpr auto kSampleBicubicHwc = sample_bicubic_hwc__neon;
#else
constexpr auto kSampleBicubicHwc = sample_bicubic_hwc;
#endif

// F.normalize's eps: a zero descriptor stays zero instead of becoming NaN.
constexpr float kNormEps = 1e-12f;

// In place v / max(||v||, eps). The sum of squares runs in channel order with fused
// multiply-adds, as the reference's norm kernel was compiled (bit-exact with it).
void l2_normalise(float* v, int n) {
  float sum_sq = 0.0f;
  for (int i = 0; i < n; ++i) sum_sq = std::fma(v[i], v[i], sum_sq);
  const float norm = std::max(std::sqrt(sum_sq), kNormEps);
  for (int i = 0; i < n; ++i) v[i] /= norm;
}

// CHW planes to HWC: hwc[p * channels + c] = chw[c * positions + p], for positions [begin, end).
void interleave_channels(const float* chw, int channels, int positions, int begin, int end, float* hwc) {
  for (int p = begin; p < end; ++p)
    for (int c = 0; c < channels; ++c) hwc[static_cast<size_t>(p) * channels + c] = chw[static_cast<size_t>(c) * positions + p];
}

// score = heatmap(nearest) * reliability(bilinear) at a candidate pixel.
float candidate_score(const SparseMaps& maps, int pixel) {
  const float gx = grid_from_pixel(static_cast<float>(pixel % maps.net_w), maps.net_w);
  const float gy = grid_from_pixel(static_cast<float>(pixel / maps.net_w), maps.net_h);
  return sample_nearest(maps.heatmap, maps.net_w, maps.net_h, gx, gy) *
         sample_bilinear(maps.reliability, maps.net_w / kCellSize, maps.net_h / kCellSize, gx, gy);
}

template <typename T>
std::unique_ptr<T[]> allocate(int n) {
  return std::unique_ptr<T[]>(new (std::nothrow) T[static_cast<size_t>(n)]);
}

}  // namespace

SparseKeypointSelector::SparseKeypointSelector(int net_w, int net_h, int capacity, ThreadPool* pool)
    : net_w_(net_w), net_h_(net_h), capacity_(std::max(capacity, 0)), pool_(pool) {
  assert(net_w >= kCellSize && net_h >= kCellSize && net_w % kCellSize == 0 &&
         net_h % kCellSize == 0);
  const int cells = (net_w / kCellSize) * (net_h / kCellSize);
  candidate_capacity_ = std::max(cells, 0) * kMaxCandidatesPerCell;
  candidate_pixel_ = allocate<int>(candidate_capacity_);
  candidate_score_ = allocate<float>(candidate_capacity_);
  order_ = allocate<int>(candidate_capacity_);
  descriptor_hwc_ = allocate<float>(cells * kDescriptorDim);
  band_found_ = allocate<int>(net_h / kCellSize);
  if (!candidate_pixel_ || !candidate_score_ || !order_ || !descriptor_hwc_ || !band_found_)
    capacity_ = candidate_capacity_ = 0;
}

size_t SparseKeypointSelector::scratch_bytes() const {
  const size_t cells_h = static_cast<size_t>(net_h_ / kCellSize), cells = (net_w_ / kCellSize) * cells_h;
  return static_cast<size_t>(candidate_capacity_) * (2 * sizeof(int) + sizeof(float)) +
         (capacity_ > 0 ? cells * kDescriptorDim * sizeof(float) + cells_h * sizeof(int) : 0);
}

int SparseKeypointSelector::score_candidates_in_one_scan(const SparseMaps& maps, float threshold) {
  const PeakCandidates peaks = find_peak_candidates(maps.heatmap, net_w_, net_h_, threshold, 0, net_h_,
                                                    candidate_pixel_.get(), candidate_capacity_);
  dropped_candidates_ = peaks.found - peaks.stored;
  int positive = 0;
  for (int i = 0; i < peaks.stored; ++i) {
    const int pixel = candidate_pixel_[i];
    const float score = candidate_score(maps, pixel);
    if (!(score > 0.0f)) continue;
    candidate_pixel_[positive] = pixel;
    candidate_score_[positive] = score;
    ++positive;
  }
  return positive;
}

int SparseKeypointSelector::select(const SparseMaps& maps, float threshold, int top_k,
                                   float scale_x, float scale_y, float* xy, float* scores,
                                   float* descriptors) {
  dropped_candidates_ = 0;
  assert(maps.net_w == net_w_ && maps.net_h == net_h_);
  if (maps.net_w != net_w_ || maps.net_h != net_h_ || capacity_ == 0 || top_k <= 0) return 0;
  assert(maps.heatmap && maps.reliability && maps.descriptor_map && xy && scores && descriptors);
  const int cells_w = net_w_ / kCellSize, cells_h = net_h_ / kCellSize;

  // 1-2. Each band of one cell row scans its 8 rows into its own share of the scratch
  // (kMaxCandidatesPerCell per cell of the row) and scores its candidates.
  const int band_capacity = cells_w * kMaxCandidatesPerCell;
  parallel_for_or_inline(pool_, cells_h, 1, [&](int begin, int end) {
    for (int band = begin; band < end; ++band) {
      int* pixels = candidate_pixel_.get() + static_cast<size_t>(band) * band_capacity;
      float* score = candidate_score_.get() + static_cast<size_t>(band) * band_capacity;
      const PeakCandidates peaks = find_peak_candidates(maps.heatmap, net_w_, net_h_, threshold, band * kCellSize,
                                                        (band + 1) * kCellSize, pixels, band_capacity);
      band_found_[band] = peaks.found;
      for (int i = 0; i < peaks.stored; ++i) score[i] = candidate_score(maps, pixels[i]);
    }
  });

  // Keep the positive ones, in candidate order (band after band, moved to the front). The
  // reference drops scores <= 0 only after top-k, but scores are never negative, so zeros would
  // rank last and dropping them first selects the same keypoints (and keeps NaN out of the sort).
  // A band that found more than its share (not with a softmax heatmap and threshold >= 0.05):
  // one scan instead, which keeps the first candidates in row-major order, as many as the whole
  // scratch holds.
  bool band_overflowed = false;
  for (int band = 0; band < cells_h; ++band) band_overflowed |= band_found_[band] > band_capacity;
  int positive = 0;
  if (band_overflowed) {
    positive = score_candidates_in_one_scan(maps, threshold);
  } else {
    for (int band = 0; band < cells_h; ++band) {
      const size_t first = static_cast<size_t>(band) * band_capacity;
      for (int i = 0; i < band_found_[band]; ++i) {
        if (!(candidate_score_[first + i] > 0.0f)) continue;
        candidate_pixel_[positive] = candidate_pixel_[first + i];
        candidate_score_[positive] = candidate_score_[first + i];
        ++positive;
      }
    }
  }

  const int count =
      select_top_k(candidate_score_.get(), positive, std::min(top_k, capacity_), order_.get());
  if (count == 0) return 0;
  // 4. The descriptor map interleaved, then each keypoint's descriptor, on the pool.
  const int cells = cells_w * cells_h;
  parallel_for_or_inline(pool_, cells, kCellGrain, [&](int begin, int end) {
    interleave_channels(maps.descriptor_map, kDescriptorDim, cells, begin, end, descriptor_hwc_.get());
  });
  parallel_for_or_inline(pool_, count, kKeypointGrain, [&](int begin, int end) {
    for (int k = begin; k < end; ++k) {
      const int best = order_[k];
      const int pixel = candidate_pixel_[best];
      const float x = static_cast<float>(pixel % net_w_), y = static_cast<float>(pixel / net_w_);
      xy[2 * k] = x * scale_x;
      xy[2 * k + 1] = y * scale_y;
      scores[k] = candidate_score_[best];
      float* descriptor = descriptors + static_cast<size_t>(k) * kDescriptorDim;
      kSampleBicubicHwc(descriptor_hwc_.get(), kDescriptorDim, cells_w, cells_h, grid_from_pixel(x, net_w_),
                        grid_from_pixel(y, net_h_), zero_descriptor_, descriptor);
      l2_normalise(descriptor, kDescriptorDim);
    }
  });
  return count;
}

}  // namespace xfeat
