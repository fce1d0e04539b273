#include "platform/stream/byte_ring.h"

#include <cassert>
#include <cstring>

namespace xfeat::stream {

bool ByteRing::push(const uint8_t* bytes, size_t n) {
  if (n > free_space()) return false;
  if (n == 0) return true;
  size_t tail = head_ + size_;
  if (tail >= capacity_) tail -= capacity_;
  const size_t until_end = capacity_ - tail;
  const size_t first = n < until_end ? n : until_end;
  std::memcpy(data_ + tail, bytes, first);
  std::memcpy(data_, bytes + first, n - first);
  size_ += n;
  return true;
}

ByteRing::Pieces ByteRing::pieces() const {
  const size_t until_end = capacity_ - head_;
  if (size_ <= until_end) return {data_ + head_, size_, data_, 0};
  return {data_ + head_, until_end, data_, size_ - until_end};
}

void ByteRing::consume(size_t n) {
  assert(n <= size_);
  size_ -= n;
  head_ = size_ == 0 ? 0 : (head_ + n) % capacity_;  // restart at 0 when empty: fewer wraps
}

}  // namespace xfeat::stream
