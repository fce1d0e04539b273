// `xfeat track` as the CLI tests run it on TUM fr2_desk: the command with its stream read back,
// and the geometry checks of reference-frame streams. Include in one test file per binary; the
// binary defines XFEAT_CLI_PATH (tests/cli/CMakeLists.txt).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/cli/stream_frames.h"
#include "tests/support/run_command.h"

namespace xfeat::testing {

inline const std::string kXfeat = XFEAT_CLI_PATH;
constexpr char kTum[] = "data/tum_fr2_desk";
constexpr float kTumWidth = 640, kTumHeight = 480;
// JSONL coordinates have 3 decimals: a value and its copy agree within half of 0.001, plus the
// float32 the parser reads them into.
constexpr float kCoordTolerance = 0.001f;

struct TrackRun {
  CommandResult result;
  std::vector<StreamFrame> frames;
  std::string parse_error;  // empty when the stream parsed
};

// `xfeat track --source images:DIR --out FILE --quiet EXTRA`, its stream read back.
inline TrackRun run_track(const std::string& dir, const std::string& extra, bool binary = false) {
  TrackRun run;
  const std::string out = make_temp_dir("track") + (binary ? "/out.bin" : "/out.jsonl");
  run.result = run_command(kXfeat + " track --source images:" + dir + " --out " + out + " --quiet " + extra);
  const std::string bytes = slurp(out);
  const bool ok = binary ? decode_binary_stream(bytes, &run.frames, &run.parse_error)
                         : parse_jsonl_stream(bytes, &run.frames, &run.parse_error);
  if (ok) run.parse_error.clear();
  return run;
}

#define ASSERT_RUN_OK(run)                                          \
  ASSERT_EQ((run).result.exit_code, 0) << (run).result.err;         \
  ASSERT_TRUE((run).parse_error.empty()) << (run).parse_error

inline bool inside_source(float x, float y) { return x >= 0 && x < kTumWidth && y >= 0 && y < kTumHeight; }

struct SourcePoint {
  double x, y;
};

// Where H (row-major, source pixels) takes (x, y).
inline SourcePoint map_point(const double* h, double x, double y) {
  const double w = h[6] * x + h[7] * y + h[8];
  return {(h[0] * x + h[1] * y + h[2]) / w, (h[3] * x + h[4] * y + h[5]) / w};
}

// Reference-frame mode's RANSAC threshold, 4 px of the 480x360 graph frame, in TUM's 640x480
// source pixels (plus the JSONL rounding).
constexpr double kInlierThresholdSourcePx = 4.0 * 640 / 480 + 0.01;

// The largest distance from H(prev_x, prev_y) to (x, y) over the frame's inliers: H and the
// points must be in the same (source) pixels for it to stay under the threshold.
inline double max_inlier_reprojection(const StreamFrame& f) {
  double worst = 0.0;
  for (const TrackedPoint& p : f.tracks) {
    if (!p.inlier) continue;
    const SourcePoint q = map_point(f.homography, p.prev_x, p.prev_y);
    worst = std::max(worst, std::hypot(q.x - p.x, q.y - p.y));
  }
  return worst;
}

}  // namespace xfeat::testing
