// libFuzzer entry point for the match stream's JSON Lines parser (docs/stream-format.md).
#include <cstddef>
#include <cstdint>

#include "platform/stream/jsonl_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static xfeat::TrackFrame frame(64);  // a small capacity, so "too many points" is reachable
  (void)xfeat::stream::parse_jsonl(reinterpret_cast<const char*>(data), size, &frame);
  return 0;
}
