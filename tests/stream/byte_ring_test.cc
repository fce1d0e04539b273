// The client send queue: FIFO order across the wrap, whole pushes or nothing.
#include <gtest/gtest.h>

#include <vector>

#include "platform/stream/byte_ring.h"

namespace xfeat::stream {
namespace {

std::vector<uint8_t> drain(ByteRing& ring, size_t n) {
  std::vector<uint8_t> out;
  const ByteRing::Pieces p = ring.pieces();
  out.insert(out.end(), p.first, p.first + p.first_size);
  out.insert(out.end(), p.second, p.second + p.second_size);
  out.resize(n);
  ring.consume(n);
  return out;
}

TEST(ByteRing, KeepsOrderAcrossTheWrap) {
  uint8_t storage[10];
  ByteRing ring(storage, sizeof storage);
  const uint8_t a[6] = {1, 2, 3, 4, 5, 6};
  const uint8_t b[7] = {7, 8, 9, 10, 11, 12, 13};
  ASSERT_TRUE(ring.push(a, 6));
  EXPECT_EQ(drain(ring, 4), (std::vector<uint8_t>{1, 2, 3, 4}));
  ASSERT_TRUE(ring.push(b, 7));  // wraps: 2 left + 7 = 9 of 10
  EXPECT_EQ(ring.size(), 9u);
  const ByteRing::Pieces p = ring.pieces();
  EXPECT_EQ(p.first_size + p.second_size, 9u);
  EXPECT_GT(p.second_size, 0u);
  EXPECT_EQ(drain(ring, 9), (std::vector<uint8_t>{5, 6, 7, 8, 9, 10, 11, 12, 13}));
  EXPECT_TRUE(ring.empty());
}

TEST(ByteRing, RefusesWhatDoesNotFitWithoutChangingAnything) {
  uint8_t storage[8];
  ByteRing ring(storage, sizeof storage);
  const uint8_t bytes[9] = {};
  EXPECT_FALSE(ring.push(bytes, 9));
  EXPECT_TRUE(ring.push(bytes, 5));
  EXPECT_FALSE(ring.push(bytes, 4));
  EXPECT_EQ(ring.size(), 5u);
  EXPECT_EQ(ring.free_space(), 3u);
  ring.clear();
  EXPECT_TRUE(ring.push(bytes, 8));
}

}  // namespace
}  // namespace xfeat::stream
