// Mutual nearest neighbours on cosine similarity, as the reference XFeat matcher (`mnn` in
// tools/xfeat_reference.py, `match` in the published XFeat): sim = d0 d1^T; m01[i] = argmax_j,
// m10[j] = argmax_i (first index on ties, as torch.argmax); i and m01[i] match when
// m10[m01[i]] == i and, if min_cossim > 0, max_j sim[i][j] > min_cossim.
//
// The similarity matrix is computed in tiles (f32_similarity_tile) and reduced on the fly into
// running row and column maxima, so n0 x n1 is never stored: scratch is O(capacity), allocated
// by the constructor; match() never allocates. Descriptors must be finite (NaN would compare
// differently from torch.argmax).
//
//   MnnMatcher matcher(4096);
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

class MnnMatcher {
 public:
  // No similarity threshold, as the published match_xfeat. The real-time demo uses 0.82.
  static constexpr float kNoMinCossim = -1.0f;

  // `capacity`: most descriptors either side of one match() call.
  explicit MnnMatcher(int capacity = kDefaultTopK);
  int capacity() const { return capacity_; }

  // d0: n0 x 64, d1: n1 x 64, row-major, unit length. Writes the mutual pairs to `out` in
  // ascending i0; out->capacity() must be >= min(n0, n1). n0 or n1 = 0 gives no matches.
  Status match(const float* d0, int n0, const float* d1, int n1, Matches* out,
               float min_cossim = kNoMinCossim);
  Status match(const Features& f0, const Features& f1, Matches* out, float min_cossim = kNoMinCossim);

 private:
  void reduce_tile(int row0, int rows, int col0, int cols);

  int capacity_;
  std::vector<float> d1_t_;      // [64][capacity_]: d1 transposed for the tile kernel
  std::vector<float> tile_;      // [kRowTile][kColTile] similarities of one tile
  std::vector<float> row_best_;  // [capacity_] running max over j of sim[i][j]
  std::vector<int32_t> row_arg_;
  std::vector<float> col_best_;  // [capacity_] running max over i of sim[i][j]
  std::vector<int32_t> col_arg_;
};

}  // namespace xfeat
