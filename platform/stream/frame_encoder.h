// Turns TrackFrames into match-stream bytes (JSON Lines or binary) in a buffer allocated once for
// the tracker's capacity, ready for MatchSink::write(data(), size()).
//
//   FrameEncoder encoder(StreamFormat::kJsonl, tracker_capacity);
//   if (Status s = encoder.encode(frame); !s) return s;
//   return sink->write(encoder.data(), encoder.size());
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "platform/stream/jsonl_format.h"
#include "xfeat/status.h"
#include "xfeat/track_frame.h"

namespace xfeat::stream {

enum class StreamFormat { kJsonl, kBinary };

// "jsonl" or "binary" (command-line spelling).
Status parse_stream_format(const char* name, StreamFormat* out);

class FrameEncoder {
 public:
  // Frames up to `capacity` points encode without allocating.
  FrameEncoder(StreamFormat format, int capacity, JsonlOptions jsonl = {});

  Status encode(const TrackFrame& frame);
  const uint8_t* data() const { return buffer_.data(); }
  size_t size() const { return size_; }
  StreamFormat format() const { return format_; }

 private:
  StreamFormat format_;
  JsonlOptions jsonl_;
  std::vector<uint8_t> buffer_;
  size_t size_ = 0;
};

}  // namespace xfeat::stream
