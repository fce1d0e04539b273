// Reading the binary match stream back: validates one frame (magic, version, count, length, CRC)
// and fills a preallocated TrackFrame. Used by the tests and by tools that consume the stream.
#pragma once

#include <cstddef>
#include <cstdint>

#include "xfeat/status.h"
#include "xfeat/track_frame.h"

namespace xfeat::stream {

// Why a frame was refused. kTruncated alone means "not enough bytes yet": a stream reader keeps
// them and reads more; every other error means the bytes are not a valid frame.
enum class BinaryDecodeError {
  kNone,
  kTruncated,
  kBadMagic,
  kBadVersion,
  kBadCount,     // above kBinaryMaxRecords or above the output's capacity
  kBadCrc,
};

const char* binary_decode_error_name(BinaryDecodeError error);

// Decodes the frame at the start of data[0, n). On success *frame_size is its length in bytes
// (the next frame starts there). `error` (optional) receives the reason on failure. `out` is only
// written once the CRC has been verified.
Status decode_binary(const uint8_t* data, size_t n, TrackFrame* out, size_t* frame_size,
                     BinaryDecodeError* error = nullptr);

}  // namespace xfeat::stream
