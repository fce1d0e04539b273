// CRC-32/IEEE against published check values (the same as Python's zlib.crc32).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "platform/stream/crc32.h"

namespace xfeat::stream {
namespace {

uint32_t crc_of(const char* text) {
  return crc32(reinterpret_cast<const uint8_t*>(text), std::strlen(text));
}

TEST(Crc32, KnownVectors) {
  EXPECT_EQ(crc_of("123456789"), 0xCBF43926u);  // the catalogue's check value
  EXPECT_EQ(crc_of(""), 0x00000000u);
  EXPECT_EQ(crc_of("a"), 0xE8B7BE43u);
  EXPECT_EQ(crc_of("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
  const std::vector<uint8_t> zeros(32, 0);
  EXPECT_EQ(crc32(zeros.data(), zeros.size()), 0x190A55ADu);
}

TEST(Crc32, ChainingEqualsOneShot) {
  const char* text = "123456789";
  const auto* bytes = reinterpret_cast<const uint8_t*>(text);
  for (size_t split = 0; split <= 9; ++split) {
    EXPECT_EQ(crc32(bytes + split, 9 - split, crc32(bytes, split)), 0xCBF43926u) << split;
  }
}

}  // namespace
}  // namespace xfeat::stream
