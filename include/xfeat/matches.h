// Correspondences between two frames' keypoints, in fixed-capacity storage allocated once, so
// that matching per frame never allocates.
#pragma once

#include <cstddef>  // before include/xfeat/features.h, which uses size_t without it
#include <cstdint>
#include <vector>

#include "xfeat/features.h"

namespace xfeat {

struct Match {
  int32_t i0;        // keypoint index in the first (query) set
  int32_t i1;        // keypoint index in the second set
  float similarity;  // cosine similarity of the two descriptors
};

struct Matches {
  explicit Matches(int capacity = kDefaultTopK) : pairs(capacity) {}
  int capacity() const { return static_cast<int>(pairs.size()); }

  int count = 0;             // valid entries of `pairs`, ascending i0
  std::vector<Match> pairs;  // [capacity]
};

}  // namespace xfeat
