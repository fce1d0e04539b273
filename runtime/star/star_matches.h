// XFeat* matches between two frames, in fixed-capacity storage allocated once, so that matching
// per pair never allocates.
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/star/dense_features.h"

namespace xfeat {

struct StarMatch {
  float x0, y0;      // first frame, refined: coarse cell corner + predicted offset, frame pixels
  float x1, y1;      // second frame: its coarse cell corner, frame pixels
  float confidence;  // refinement confidence: the largest of the 64 offset probabilities
  int32_t i0, i1;    // the matched points' indices in the first and the second DenseFeatures
};

struct StarMatches {
  explicit StarMatches(int capacity = kStarTopK) : pairs(capacity) {}
  int capacity() const { return static_cast<int>(pairs.size()); }

  int count = 0;                 // valid entries of `pairs`, by ascending point index in the first frame
  std::vector<StarMatch> pairs;  // [capacity]
};

}  // namespace xfeat
