// XFeat*'s pair half (XFeatReference.match_star after detect_and_compute_dense): mutual nearest
// neighbours on the raw dense descriptors, then the fine_matcher MLP on each match's concatenated
// descriptors predicts where in the first frame's 8x8 cell the match lies:
//   p = softmax(3 * logits) over the 64 cell positions (index y * 8 + x)
//   confidence = max p; offset = sum p * (x - 4, y - 4); x0y0 = corner0 + offset / scale0
// and only matches with confidence > min_confidence (0.25) are kept. The MLP runs in chunks of
// kRefineRows matches through scratch reserved by the constructor; match() never allocates.
//
//   xfeat::StarMatcher matcher(*model.fine_matcher, extractor.capacity(), &extractor.pool());
//   xfeat::StarMatches matches(extractor.capacity());
//   xfeat::Status s = matcher.match(points0, points1, &matches);
#pragma once

#include <vector>

#include "runtime/dense_graph_desc.h"
#include "xfeat/matches.h"
#include "xfeat/mnn_matcher.h"
#include "runtime/star/dense_features.h"
#include "runtime/star/star_matches.h"
#include "xfeat/status.h"
#include "runtime/threads/thread_pool.h"

namespace xfeat {

class StarMatcher {
 public:
  static constexpr float kDefaultMinConfidence = 0.25f;  // match_star's fine_conf
  static constexpr int kRefineRows = 128;                // matches per MLP call

  // `capacity`: most points either side of one match() call. `pool`: threads the MLP's rows are
  // split over (it must outlive the matcher); nullptr: the calling thread only.
  explicit StarMatcher(const FineMatcherDesc& fine_matcher, int capacity = kStarTopK, ThreadPool* pool = nullptr,
                       float min_confidence = kDefaultMinConfidence);
  int capacity() const { return capacity_; }
  // Mutual nearest neighbours of the last match(), before the confidence filter.
  int coarse_matches() const { return coarse_.count; }

  // out->capacity() must be >= min(a.count, b.count).
  Status match(const DenseFeatures& a, const DenseFeatures& b, StarMatches* out);

 private:
  // Refines coarse_.pairs[first, first + rows) into `out`.
  void refine(const DenseFeatures& a, const DenseFeatures& b, int first, int rows, StarMatches* out);

  const FineMatcherDesc& mlp_;
  ThreadPool own_pool_{1};  // no worker threads: used when no pool is given
  ThreadPool& pool_;
  int capacity_;
  float min_confidence_;
  MnnMatcher mnn_;
  Matches coarse_;
  std::vector<float> input_;   // [kRefineRows][input_dim]: concat(desc0, desc1)
  std::vector<float> ping_;    // [kRefineRows][hidden_dim]
  std::vector<float> pong_;    // [kRefineRows][hidden_dim]
  std::vector<float> logits_;  // [kRefineRows][output_dim]
};

}  // namespace xfeat
