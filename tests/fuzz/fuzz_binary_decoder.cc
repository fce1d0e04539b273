// libFuzzer entry point for the match stream's binary frame decoder: every frame of the input in
// turn, as a reader of a recorded stream would.
#include <cstddef>
#include <cstdint>

#include "platform/stream/binary_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static xfeat::TrackFrame frame(64);
  size_t at = 0;
  while (at < size) {
    size_t frame_size = 0;
    if (!xfeat::stream::decode_binary(data + at, size - at, &frame, &frame_size)) break;
    if (frame_size == 0 || frame_size > size - at) __builtin_trap();  // would loop or overrun
    at += frame_size;
  }
  return 0;
}
