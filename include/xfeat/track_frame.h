// One frame of tracker output: what the match stream carries (docs/stream-format.md). Storage is
// fixed-capacity, allocated once, so producing a frame never allocates.
#pragma once

#include <cstdint>
#include <vector>

namespace xfeat {

struct TrackedPoint {
  uint32_t track_id;     // persistent across frames, never reused
  float x, y;            // position in this frame, source-frame pixels
  float prev_x, prev_y;  // matched position in the previous (or reference) frame
  int32_t age;           // frames this track has been matched in a row (1 = new match)
  bool inlier;           // passed geometric verification (true when verification is off)
  float confidence = 0;  // XFeat* tracking: the match's refinement confidence; see has_confidence
};

struct TrackFrame {
  explicit TrackFrame(int capacity = 4096) : points(capacity) {}
  int capacity() const { return static_cast<int>(points.size()); }

  uint64_t frame = 0;         // index in the stream, from 0
  int64_t t_capture_us = 0;   // capture time (CLOCK_MONOTONIC or the source's clock), microseconds
  float latency_ms = 0.0f;    // capture to output
  int count = 0;              // valid entries of `points`
  std::vector<TrackedPoint> points;
  bool has_homography = false;  // reference-frame mode: H maps reference -> current
  double homography[9] = {};    // row-major
  // Semi-dense XFeat* matches carry a confidence per point (the largest of the refinement's 64
  // offset probabilities, in (0.25, 1]); sparse matches have none (confidence 0).
  bool has_confidence = false;
};

}  // namespace xfeat
