// Reading what `xfeat track` wrote (a JSONL or binary match stream) back into plain frames, with
// the project's own parser and decoder, for the CLI tests.
#pragma once

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "platform/stream/binary_decoder.h"
#include "platform/stream/jsonl_parser.h"
#include "xfeat/track_frame.h"

namespace xfeat::testing {

// Well above any build's keypoint capacity, so the parser never refuses a frame for its size.
constexpr int kStreamCapacity = 1 << 16;

struct StreamFrame {
  uint64_t frame = 0;
  int64_t t_capture_us = 0;
  bool has_homography = false;
  double homography[9] = {};
  bool has_confidence = false;  // XFeat* tracking: TrackedPoint::confidence is set
  std::vector<TrackedPoint> tracks;
};

inline StreamFrame to_stream_frame(const TrackFrame& f) {
  StreamFrame s;
  s.frame = f.frame;
  s.t_capture_us = f.t_capture_us;
  s.has_homography = f.has_homography;
  std::memcpy(s.homography, f.homography, sizeof s.homography);
  s.has_confidence = f.has_confidence;
  s.tracks.assign(f.points.begin(), f.points.begin() + f.count);
  return s;
}

// Every line of `text` (each '\n'-terminated) through parse_jsonl. False, with the reason in
// *error, on the first line that does not parse or a last line without its newline.
inline bool parse_jsonl_stream(const std::string& text, std::vector<StreamFrame>* frames, std::string* error) {
  static TrackFrame scratch(kStreamCapacity);
  size_t begin = 0;
  while (begin < text.size()) {
    const size_t end = text.find('\n', begin);
    if (end == std::string::npos) {
      *error = "last line has no newline (a partial frame)";
      return false;
    }
    const Status s = stream::parse_jsonl(text.data() + begin, end + 1 - begin, &scratch);
    if (!s) {
      *error = "line " + std::to_string(frames->size() + 1) + ": " + s.message();
      return false;
    }
    frames->push_back(to_stream_frame(scratch));
    begin = end + 1;
  }
  return true;
}

// Every frame of a binary stream through decode_binary; false on any bad or truncated frame.
inline bool decode_binary_stream(const std::string& bytes, std::vector<StreamFrame>* frames, std::string* error) {
  static TrackFrame scratch(kStreamCapacity);
  size_t at = 0;
  while (at < bytes.size()) {
    size_t size = 0;
    stream::BinaryDecodeError why = stream::BinaryDecodeError::kNone;
    const Status s = stream::decode_binary(reinterpret_cast<const uint8_t*>(bytes.data()) + at, bytes.size() - at,
                                           &scratch, &size, &why);
    if (!s) {
      *error = "frame " + std::to_string(frames->size()) + " at byte " + std::to_string(at) + ": " +
               stream::binary_decode_error_name(why) + ": " + s.message();
      return false;
    }
    frames->push_back(to_stream_frame(scratch));
    at += size;
  }
  return true;
}

// Mean number of frames a track id appears in (the CLI summary's "mean track length").
inline double mean_track_length(const std::vector<StreamFrame>& frames) {
  std::map<uint32_t, int> seen;
  size_t total = 0;
  for (const StreamFrame& f : frames) {
    for (const TrackedPoint& p : f.tracks) ++seen[p.track_id];
    total += f.tracks.size();
  }
  return seen.empty() ? 0.0 : static_cast<double>(total) / seen.size();
}

}  // namespace xfeat::testing
