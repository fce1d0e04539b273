// libFuzzer entry point for the match stream's binary frame decoder: every frame of the input in
// turn, as a reader of a recorded stream would. Mutations seldom keep a frame's CRC-32 right, so
// the input is decoded a second time with its first frame's CRC recomputed: that reaches the
// record decoding behind the check.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "platform/stream/binary_decoder.h"
#include "platform/stream/binary_format.h"
#include "platform/stream/crc32.h"
#include "platform/stream/little_endian.h"

namespace {

void decode_all(const uint8_t* data, size_t size) {
  static xfeat::TrackFrame frame(64);
  size_t at = 0;
  while (at < size) {
    size_t frame_size = 0;
    if (!xfeat::stream::decode_binary(data + at, size - at, &frame, &frame_size)) break;
    if (frame_size == 0 || frame_size > size - at) __builtin_trap();  // would loop or overrun
    at += frame_size;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace xfeat::stream;
  decode_all(data, size);
  if (size < kBinaryHeaderBytes) return 0;
  std::vector<uint8_t> fixed(data, data + size);
  const uint32_t count = load_u32_le(fixed.data() + kBinaryOffsetCount);
  if (count > kBinaryMaxRecords || binary_frame_bytes(count) > size) return 0;
  const size_t covered = binary_frame_bytes(count) - kBinaryCrcBytes;
  store_u32_le(fixed.data() + covered, crc32(fixed.data(), covered));
  decode_all(fixed.data(), fixed.size());
  return 0;
}
