// Sparse features of one frame, in fixed-capacity storage allocated once by the constructor, so
// that filling them per frame never allocates.
#pragma once

#include <cstddef>
#include <vector>

namespace xfeat {

constexpr int kDescriptorDim = 64;

#ifndef XFEAT_TOP_K
#define XFEAT_TOP_K 4096
#endif
constexpr int kDefaultTopK = XFEAT_TOP_K;  // keypoint capacity fixed at build time

struct Features {
  explicit Features(int capacity = kDefaultTopK)
      : xy(2 * static_cast<size_t>(capacity)), scores(capacity),
        descriptors(kDescriptorDim * static_cast<size_t>(capacity)) {}

  int capacity() const { return static_cast<int>(scores.size()); }

  int count = 0;                   // valid keypoints, sorted by score, best first
  std::vector<float> xy;           // [capacity][2] x, y in frame pixels
  std::vector<float> scores;       // [capacity]
  std::vector<float> descriptors;  // [capacity][64], unit length
};

}  // namespace xfeat
