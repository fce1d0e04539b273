#include "platform/stream/crc32.h"

#include <array>

namespace xfeat::stream {
namespace {

constexpr uint32_t kReflectedPolynomial = 0xEDB88320u;

// One table of 256 entries (1 KiB), built at compile time: byte-at-a-time is fast enough for a
// few hundred KiB per frame and keeps the code small.
constexpr std::array<uint32_t, 256> make_table() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) c = (c & 1u) ? (c >> 1) ^ kReflectedPolynomial : c >> 1;
    table[i] = c;
  }
  return table;
}

constexpr std::array<uint32_t, 256> kTable = make_table();

}  // namespace

uint32_t crc32(const uint8_t* data, size_t n, uint32_t crc) {
  // The running value is kept complemented, so chaining calls works like zlib's crc32().
  uint32_t c = ~crc;
  for (size_t i = 0; i < n; ++i) c = kTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return ~c;
}

}  // namespace xfeat::stream
