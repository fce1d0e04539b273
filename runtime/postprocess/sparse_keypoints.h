// Sparse XFeat keypoints from the network's maps: XFeatReference.detect_and_compute after the
// network, reproduced exactly.
//
//   1. candidates: 5x5 NMS peaks of the heatmap above `threshold`, row-major (peak_candidates.h)
//   2. score = heatmap(nearest) * reliability(bilinear) at the candidate (grid_sample.h)
//   3. best `top_k` by score, ties in candidate order (top_k.h); only scores > 0 are kept
//   4. descriptor = descriptor_map(bicubic) at the keypoint, L2-normalised
//
// With a ThreadPool, steps 1-2 run per band of one cell row (8 pixel rows) and step 4 per range
// of keypoints on its threads; only the compaction of the bands and step 3 stay on the caller.
// The result is the same at every thread count (and without a pool).
//
// Usage:
//   SparseKeypointSelector selector(480, 352, 4096, &pool);  // allocates, once
//   SparseMaps maps{heat, reliability, descriptors, 480, 352};
//   int n = selector.select(maps, 0.05f, 4096, 1.0f, 360.0f / 352.0f, xy, scores, desc);
#pragma once

#include <cstddef>
#include <memory>

#include "xfeat/features.h"  // kDescriptorDim

namespace xfeat {

class ThreadPool;

// The heatmap, reliability and descriptor maps share 8x8 cells: the two last are 1/8 resolution.
constexpr int kCellSize = 8;

// Network outputs at network resolution net_w x net_h (multiples of 8), planar float32.
struct SparseMaps {
  const float* heatmap;         // net_h x net_w keypoint probabilities (softmax, dustbin dropped)
  const float* reliability;     // (net_h / 8) x (net_w / 8), sigmoid applied
  const float* descriptor_map;  // 64 x (net_h / 8) x (net_w / 8), L2-normalised per cell
  int net_w, net_h;
};

class SparseKeypointSelector {
 public:
  // Allocates all scratch here, once. `capacity` bounds the keypoints one select() writes.
  // If the allocation fails, capacity() is 0 and select() returns 0. `pool` (optional, not
  // owned, outliving the selector): the threads select() shares its work with.
  SparseKeypointSelector(int net_w, int net_h, int capacity, ThreadPool* pool = nullptr);

  // Writes up to min(top_k, capacity) keypoints sorted by score (desc); returns the count.
  // xy: [n][2] (x, y) multiplied by (scale_x, scale_y) (frame pixels / network pixels),
  // scores: [n], descriptors: [n][64]. Maps of another size than the constructor's give 0.
  int select(const SparseMaps& maps, float threshold, int top_k, float scale_x, float scale_y,
             float* xy, float* scores, float* descriptors);

  size_t scratch_bytes() const;
  int capacity() const { return capacity_; }

  // NMS candidates the last select() found but had no room for (0 for a real softmax heatmap
  // and threshold >= 0.05). The first ones in row-major order are the ones kept.
  int dropped_candidates() const { return dropped_candidates_; }

 private:
  // Steps 1-2 in one scan of the whole heatmap into the whole scratch, on the calling thread:
  // when a band found more candidates than its share holds.
  int score_candidates_in_one_scan(const SparseMaps& maps, float threshold);

  int net_w_, net_h_, capacity_;
  ThreadPool* pool_;
  int candidate_capacity_;
  int dropped_candidates_ = 0;
  std::unique_ptr<int[]> band_found_;         // per cell row: the candidates its band found
  std::unique_ptr<int[]> candidate_pixel_;    // y * net_w + x of each NMS candidate
  std::unique_ptr<float[]> candidate_score_;  // their scores
  std::unique_ptr<int[]> order_;              // candidate indices, best first
  std::unique_ptr<float[]> descriptor_hwc_;   // the descriptor map interleaved, [cell][64]
  float zero_descriptor_[kDescriptorDim] = {};  // the bicubic taps in the padding
};

}  // namespace xfeat
