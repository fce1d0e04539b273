// Reading one line of the JSON Lines match stream back into a preallocated TrackFrame. A small
// JSON reader for this format's shape: keys in any order, unknown keys skipped (newer writers
// may add some), numbers read with std::from_chars (locale-independent, no allocation).
#pragma once

#include <cstddef>

#include "xfeat/status.h"
#include "xfeat/track_frame.h"

namespace xfeat::stream {

// Parses line[0, n) (a trailing '\n' or '\r\n' is allowed). Required keys: frame, t_capture_us,
// latency_ms, tracks; "count", when present, must equal the number of tracks, and so must the
// length of "confidence" (XFeat* tracking; sets has_confidence). A null number reads as NaN;
// inlier accepts 0/1 and false/true. Fails when the tracks exceed out's capacity.
Status parse_jsonl(const char* line, size_t n, TrackFrame* out);

}  // namespace xfeat::stream
