// Random unit descriptors for matcher tests, from a fixed seed.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "xfeat/features.h"

namespace xfeat::testing {

inline std::vector<float> random_unit_descriptors(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::vector<float> d(static_cast<size_t>(n) * kDescriptorDim);
  for (int i = 0; i < n; ++i) {
    float* row = d.data() + static_cast<size_t>(i) * kDescriptorDim;
    double sq = 0.0;
    for (int k = 0; k < kDescriptorDim; ++k) {
      row[k] = normal(rng);
      sq += row[k] * row[k];
    }
    const float inv = static_cast<float>(1.0 / std::sqrt(sq));
    for (int k = 0; k < kDescriptorDim; ++k) row[k] *= inv;
  }
  return d;
}

// `n` descriptors transposed for the similarity tile: 64 rows of `stride` floats, descriptor c in
// column c, `fill` past column n (so a read or write outside the tile shows).
inline std::vector<float> transposed_descriptors(const std::vector<float>& d, int n, int stride, float fill) {
  std::vector<float> t(static_cast<size_t>(kDescriptorDim) * stride, fill);
  for (int c = 0; c < n; ++c)
    for (int k = 0; k < kDescriptorDim; ++k)
      t[static_cast<size_t>(k) * stride + c] = d[static_cast<size_t>(c) * kDescriptorDim + k];
  return t;
}

}  // namespace xfeat::testing
