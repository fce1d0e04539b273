// The semi-dense points of one frame for XFeat* (detect_and_compute_dense): positions, the
// pyramid scale each came from and raw (not normalised) descriptors, in fixed-capacity storage
// allocated once, so that filling them per frame never allocates.
#pragma once

#include <cstddef>
#include <vector>

#include "xfeat/features.h"

namespace xfeat {

// match_star's top_k: cells kept per frame over both scales (20% / 80%).
constexpr int kStarTopK = 10000;

struct DenseFeatures {
  explicit DenseFeatures(int capacity = kStarTopK)
      : xy(2 * static_cast<size_t>(capacity)), inv_scale(capacity),
        descriptors(kDescriptorDim * static_cast<size_t>(capacity)) {}

  int capacity() const { return static_cast<int>(inv_scale.size()); }

  // Valid points: the downscaled level's cells by descending reliability, then the upscaled one's.
  int count = 0;
  std::vector<float> xy;           // [capacity][2] cell corners x, y in frame pixels
  std::vector<float> inv_scale;    // [capacity] frame pixels per pixel of the point's level (1 / scale)
  std::vector<float> descriptors;  // [capacity][64] dense descriptors as the network gave them
};

}  // namespace xfeat
