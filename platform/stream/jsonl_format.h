// The JSON Lines match stream (docs/stream-format.md, "JSON Lines"): one object per frame, one
// line per object. Written into a caller-owned buffer without allocating.
//
//   {"frame":12,"t_capture_us":1305031102175304,"latency_ms":18.250,"count":1,
//    "tracks":[[7,101.250,55.500,100.875,55.125,3,1]]}
//
// Frames with has_confidence add "confidence":[0.912] (one per track, in the tracks' order).
#pragma once

#include <cstddef>

#include "xfeat/status.h"
#include "xfeat/track_frame.h"

namespace xfeat::stream {

struct JsonlOptions {
  // Reference-frame mode: every line carries "homography" (an array, or null when none was
  // found). Otherwise the key only appears for frames that have one.
  bool reference_mode = false;
};

// Upper bounds used to size buffers: any frame of `capacity` points fits in
// jsonl_max_bytes(capacity) (line, '\n' and the terminating NUL included). A track takes at most
// 87 bytes ('[', id 10, 4 numbers of 14 and their commas, age 11, ",1]", ',') and its confidence
// 15 (a number and a comma).
constexpr size_t kJsonlHeaderMaxBytes = 512;
constexpr size_t kJsonlTrackMaxBytes = 112;
constexpr size_t jsonl_max_bytes(size_t capacity) {
  return kJsonlHeaderMaxBytes + capacity * kJsonlTrackMaxBytes;
}

// Writes the frame as one line ending in '\n' into buf[0, cap), NUL-terminated. *length is the
// line's length including '\n', excluding the NUL. Fails when the buffer is too small.
Status format_jsonl(const TrackFrame& frame, const JsonlOptions& options, char* buf, size_t cap,
                    size_t* length);

}  // namespace xfeat::stream
