// A fixed-capacity FIFO of bytes over caller-owned storage: one per TCP client, holding the frames
// its socket could not take yet. Storage is handed in once, so queueing never allocates.
#pragma once

#include <cstddef>
#include <cstdint>

namespace xfeat::stream {

class ByteRing {
 public:
  ByteRing() = default;
  ByteRing(uint8_t* storage, size_t capacity) : data_(storage), capacity_(capacity) {}

  size_t capacity() const { return capacity_; }
  size_t size() const { return size_; }
  size_t free_space() const { return capacity_ - size_; }
  bool empty() const { return size_ == 0; }
  void clear() { head_ = size_ = 0; }

  // Appends all `n` bytes; the caller checks free_space() first (frames are queued whole or not
  // at all). Returns false, changing nothing, when they do not fit.
  bool push(const uint8_t* bytes, size_t n);

  // The queued bytes as at most two contiguous pieces, oldest first (the second is empty unless
  // the data wraps around the end of the storage).
  struct Pieces {
    const uint8_t* first;
    size_t first_size;
    const uint8_t* second;
    size_t second_size;
  };
  Pieces pieces() const;

  // Drops the `n` oldest bytes (n <= size()), e.g. after the socket accepted them.
  void consume(size_t n);

 private:
  uint8_t* data_ = nullptr;
  size_t capacity_ = 0;
  size_t head_ = 0;  // index of the oldest byte
  size_t size_ = 0;
};

}  // namespace xfeat::stream
