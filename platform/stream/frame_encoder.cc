#include "platform/stream/frame_encoder.h"

#include <cstring>

#include "platform/stream/binary_format.h"

namespace xfeat::stream {

Status parse_stream_format(const char* name, StreamFormat* out) {
  if (std::strcmp(name, "jsonl") == 0) {
    *out = StreamFormat::kJsonl;
  } else if (std::strcmp(name, "binary") == 0) {
    *out = StreamFormat::kBinary;
  } else {
    return Status::error("unknown stream format '%s' (expected jsonl or binary)", name);
  }
  return Status::ok();
}

FrameEncoder::FrameEncoder(StreamFormat format, int capacity, JsonlOptions jsonl)
    : format_(format), jsonl_(jsonl) {
  const size_t points = capacity > 0 ? static_cast<size_t>(capacity) : 0;
  buffer_.resize(format == StreamFormat::kJsonl ? jsonl_max_bytes(points)
                                                : binary_frame_bytes(points));
}

Status FrameEncoder::encode(const TrackFrame& frame) {
  size_ = 0;
  if (format_ == StreamFormat::kBinary) {
    return encode_binary(frame, buffer_.data(), buffer_.size(), &size_);
  }
  return format_jsonl(frame, jsonl_, reinterpret_cast<char*>(buffer_.data()), buffer_.size(),
                      &size_);
}

}  // namespace xfeat::stream
