#include "codegen/io/torch_storage_type.h"

#include <cmath>
#include <cstring>

namespace xfeat::codegen {
namespace {

uint64_t load_le(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

float bits_to_float(uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

float f32(const uint8_t* p) { return bits_to_float(static_cast<uint32_t>(load_le(p, 4))); }

float f64(const uint8_t* p) {
  const uint64_t bits = load_le(p, 8);
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return static_cast<float>(d);
}

// IEEE binary16 widened exactly; subnormals are scaled by hand since float has no such format.
float f16(const uint8_t* p) {
  const uint32_t h = static_cast<uint32_t>(load_le(p, 2));
  const uint32_t sign = (h >> 15) & 1;
  const uint32_t exponent = (h >> 10) & 0x1f;
  const uint32_t mantissa = h & 0x3ff;
  float magnitude;
  if (exponent == 0) {
    magnitude = std::ldexp(static_cast<float>(mantissa), -24);
  } else if (exponent == 0x1f) {
    magnitude = mantissa ? NAN : INFINITY;
  } else {
    magnitude = bits_to_float(((exponent + 112) << 23) | (mantissa << 13));
  }
  return sign ? -magnitude : magnitude;
}

// bfloat16 is the top half of a float32.
float bf16(const uint8_t* p) { return bits_to_float(static_cast<uint32_t>(load_le(p, 2)) << 16); }

template <typename Int>
float integer(const uint8_t* p) {
  return static_cast<float>(static_cast<Int>(load_le(p, sizeof(Int))));
}

float boolean(const uint8_t* p) { return p[0] ? 1.0f : 0.0f; }

const TorchStorageType kStorageTypes[] = {
    {"torch FloatStorage", 4, true, &f32},
    {"torch DoubleStorage", 8, true, &f64},
    {"torch HalfStorage", 2, true, &f16},
    {"torch BFloat16Storage", 2, true, &bf16},
    {"torch LongStorage", 8, false, &integer<int64_t>},
    {"torch IntStorage", 4, false, &integer<int32_t>},
    {"torch ShortStorage", 2, false, &integer<int16_t>},
    {"torch CharStorage", 1, false, &integer<int8_t>},
    {"torch ByteStorage", 1, false, &integer<uint8_t>},
    {"torch BoolStorage", 1, false, &boolean},
};

}  // namespace

const TorchStorageType* find_torch_storage_type(const std::string& global) {
  for (const TorchStorageType& type : kStorageTypes) {
    if (global == type.global) return &type;
  }
  return nullptr;
}

}  // namespace xfeat::codegen
