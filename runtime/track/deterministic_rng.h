// SplitMix64: a tiny seedable generator whose sequence is the same on every platform and
// standard library (std:: distributions are not specified bit-exactly), so RANSAC draws the same
// samples, and returns the same model, for the same seed everywhere.
#pragma once

#include <cstdint>

namespace xfeat {

class DeterministicRng {
 public:
  explicit DeterministicRng(uint64_t seed) : state_(seed) {}

  uint64_t next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }

  // Uniform in [0, n) for 0 < n < 2^31 by multiply-shift of the top 32 bits: no division, and a
  // bias below n / 2^32, negligible for keypoint counts.
  int below(int n) { return static_cast<int>(((next() >> 32) * static_cast<uint64_t>(n)) >> 32); }

 private:
  uint64_t state_;
};

}  // namespace xfeat
