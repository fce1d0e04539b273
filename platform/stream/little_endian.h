// Byte-order helpers for the binary match stream: it is little-endian on every host, so fields are
// stored byte by byte instead of memcpy'd (which would follow the host's order).
#pragma once

#include <cstdint>
#include <cstring>

namespace xfeat::stream {

inline void store_u16_le(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}

inline void store_u32_le(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}

inline void store_u64_le(uint8_t* p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}

inline void store_f32_le(uint8_t* p, float v) {
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  store_u32_le(p, bits);
}

inline void store_f64_le(uint8_t* p, double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  store_u64_le(p, bits);
}

inline uint16_t load_u16_le(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}

inline uint32_t load_u32_le(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

inline uint64_t load_u64_le(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

inline float load_f32_le(const uint8_t* p) {
  const uint32_t bits = load_u32_le(p);
  float v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

inline double load_f64_le(const uint8_t* p) {
  const uint64_t bits = load_u64_le(p);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

}  // namespace xfeat::stream
