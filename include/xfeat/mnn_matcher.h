// Mutual nearest neighbours on cosine similarity, as the reference XFeat matcher (`mnn` in
// tools/xfeat_reference.py, `match` in the published XFeat): sim = d0 d1^T; m01[i] = argmax_j,
// m10[j] = argmax_i (first index on ties, as torch.argmax); i and m01[i] match when
// m10[m01[i]] == i and, if min_cossim > 0, max_j sim[i][j] > min_cossim.
//
// The similarity matrix is computed in tiles whose kernel folds each similarity straight into
// running row and column maxima (f32_similarity_argmax_tile), so n0 x n1 is never stored: scratch
// is O(capacity x threads), allocated by the constructor; match() never allocates. With a pool,
// the rows are split over its threads, each with its own column maxima, merged in row order:
// the matches are the same at every thread count. Descriptors must be finite (NaN would compare
// differently from torch.argmax).
//
//   MnnMatcher matcher(4096, &extractor.pool());  // or no pool: the calling thread only
//   Matches matches(4096);
//   Status s = matcher.match(features0, features1, &matches);  // or min_cossim = 0.82f
#pragma once

#include <cstddef>  // before include/xfeat/features.h, which uses size_t without it
#include <cstdint>
#include <vector>

#include "xfeat/features.h"
#include "xfeat/matches.h"
#include "xfeat/status.h"

namespace xfeat {

class ThreadPool;  // runtime/threads/thread_pool.h

class MnnMatcher {
 public:
  // No similarity threshold, as the published match_xfeat. The real-time demo uses 0.82.
  static constexpr float kNoMinCossim = -1.0f;

  // `capacity`: most descriptors either side of one match() call. `pool`: threads match() splits
  // the rows over (it must outlive the matcher); nullptr: the calling thread only.
  explicit MnnMatcher(int capacity = kDefaultTopK, ThreadPool* pool = nullptr);
  int capacity() const { return capacity_; }

  // d0: n0 x 64, d1: n1 x 64, row-major, unit length. Writes the mutual pairs to `out` in
  // ascending i0; out->capacity() must be >= min(n0, n1). n0 or n1 = 0 gives no matches.
  Status match(const float* d0, int n0, const float* d1, int n1, Matches* out,
               float min_cossim = kNoMinCossim);
  Status match(const Features& f0, const Features& f1, Matches* out, float min_cossim = kNoMinCossim);

 private:
  // Rows [begin, end) of d0 against all of d1 into part `part`'s column maxima.
  void match_rows(int part, int begin, int end);

  int capacity_;
  int stride_;  // capacity_ rounded up to the kernels' column padding
  ThreadPool* pool_;
  int parts_;   // row ranges: the pool's threads
  std::vector<float> d1_t_;      // [64][stride_]: d1 transposed for the tile kernel
  std::vector<float> row_best_;  // [capacity_] running max over j of sim[i][j]
  std::vector<int32_t> row_arg_;
  std::vector<float> col_best_;  // [parts_][stride_] running max over part p's i of sim[i][j]
  std::vector<int32_t> col_arg_;
  // The current call's inputs, for match_rows.
  const float* d0_ = nullptr;
  int n1_ = 0;
};

}  // namespace xfeat
