// The two encodings of the match stream (docs/stream-format.md).
#pragma once

#include "xfeat/status.h"

namespace xfeat::stream {

enum class StreamFormat { kJsonl, kBinary };

// "jsonl" or "binary" (command-line spelling).
Status parse_stream_format(const char* name, StreamFormat* out);

}  // namespace xfeat::stream
