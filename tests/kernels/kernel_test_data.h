// Test inputs for the kernel tests: reproducible patterns, seeded random data, and buffers with
// guard zones that catch reads and writes outside a tensor.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace xfeat::kernels::testing {

// The input make_torch_expected.py feeds torch: exact in double, rounded once to float, so C++ and
// Python build bit-identical tensors.
inline float pattern_value(int64_t i, float scale = 1.0f) {
  return static_cast<float>(((i * 7919) % 997) / 997.0 * 2.0 - 1.0) * scale;
}

inline std::vector<float> pattern(size_t n, float scale = 1.0f) {
  std::vector<float> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = pattern_value(static_cast<int64_t>(i), scale);
  return v;
}

// Fixed seed everywhere: a failure reproduces from the parameters it prints.
constexpr uint32_t kSeed = 7767517;

inline void fill_uniform(float* data, size_t n, float lo, float hi, std::mt19937& rng) {
  std::uniform_real_distribution<float> dist(lo, hi);
  for (size_t i = 0; i < n; ++i) data[i] = dist(rng);
}

// n floats with kGuard floats of `guard` either side. Inputs keep the default NaN guard, so a
// kernel reading past the tensor turns its result into NaN; outputs check guards_intact() to
// catch writes past the tensor.
class GuardedBuffer {
 public:
  static constexpr size_t kGuard = 64;

  explicit GuardedBuffer(size_t n, float guard = std::numeric_limits<float>::quiet_NaN())
      : n_(n), guard_(guard), storage_(n + 2 * kGuard, guard) {}

  float* data() { return storage_.data() + kGuard; }
  const float* data() const { return storage_.data() + kGuard; }
  size_t size() const { return n_; }
  float& operator[](size_t i) { return data()[i]; }
  float operator[](size_t i) const { return data()[i]; }

  // Compares bit patterns, so a NaN guard works too.
  bool guards_intact() const {
    for (size_t i = 0; i < kGuard; ++i) {
      if (!same_bits(storage_[i], guard_) || !same_bits(storage_[kGuard + n_ + i], guard_)) return false;
    }
    return true;
  }

 private:
  static bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

  size_t n_;
  float guard_;
  std::vector<float> storage_;
};

// Output guard: an unlikely finite value.
constexpr float kOutputGuard = -12345.678f;

// |v[i]| in a guarded buffer: the inputs of the kernel run whose outputs, |bias| + sum |w * x|,
// scale the NEON-vs-generic tolerance (kernels_neon.h).
inline GuardedBuffer absolute_values(const float* v, size_t n) {
  GuardedBuffer out(n);
  for (size_t i = 0; i < n; ++i) out[i] = v[i] < 0 ? -v[i] : v[i];
  return out;
}

}  // namespace xfeat::kernels::testing
