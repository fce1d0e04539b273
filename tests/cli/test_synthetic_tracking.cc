// End to end without dataset material: scripts/make_synthetic_sequence.py renders a textured
// scene seen through a smooth camera motion, `xfeat track` follows it, and the tracks must
// persist over several frames and move the way the camera does. Needs python3 with numpy: skipped
// without it on a developer machine, a failure under CI=true.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/cli/stream_frames.h"
#include "tests/support/emulation.h"
#include "tests/support/run_command.h"
#include "tests/support/shared_data.h"

namespace xfeat {
namespace {

using ::xfeat::testing::make_temp_dir;
using ::xfeat::testing::run_command;
using ::xfeat::testing::StreamFrame;

const std::string kXfeat = XFEAT_CLI_PATH;
const std::string kScript = std::string(XFEAT_SOURCE_DIR) + "/scripts/make_synthetic_sequence.py";
// 16 frames; 10 under emulation (tests/support/emulation.h), where each takes seconds: the checks
// are per frame, or scale with the count (the oldest track). The mean track length grows with
// the sequence (3.93 frames at 16, 3.40 at 10, 3.09 at 8 on x86-64), so 10 keeps its bound of 3.
const int kFrames = testing::frames_for_run(16, 10);

// The system python first (Debian's python3-numpy), then whatever python3 is on PATH.
std::string python_with_numpy() {
  for (const char* python : {"/usr/bin/python3", "python3"})
    if (run_command(std::string(python) + " -c 'import numpy'").exit_code == 0) return python;
  return "";
}

TEST(SyntheticTracking, TracksPersistAlongASmoothCameraMotion) {
  const std::string python = python_with_numpy();
  if (python.empty()) {
    if (::xfeat::testing::running_in_ci()) FAIL() << "CI needs python3 with numpy (python3-numpy)";
    GTEST_SKIP() << "python3 with numpy not found: cannot render the synthetic sequence";
  }
  const std::string tmp = make_temp_dir("synthetic");
  const std::string frames_dir = tmp + "/frames", out = tmp + "/tracks.jsonl";
  const auto gen = run_command(python + " " + kScript + " " + frames_dir + " --frames " + std::to_string(kFrames));
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  ASSERT_EQ(::xfeat::testing::count_entries(frames_dir), kFrames);

  const auto r = run_command(kXfeat + " track --source images:" + frames_dir + " --out " + out + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<StreamFrame> frames;
  std::string error;
  ASSERT_TRUE(::xfeat::testing::parse_jsonl_stream(::xfeat::testing::slurp(out), &frames, &error)) << error;
  ASSERT_EQ(frames.size(), static_cast<size_t>(kFrames));

  const double mean_length = ::xfeat::testing::mean_track_length(frames);
  EXPECT_GT(mean_length, 3.0) << "tracks persist over several frames";
  int32_t oldest = 0;
  for (const StreamFrame& f : frames)
    for (const TrackedPoint& p : f.tracks) oldest = std::max(oldest, p.age);
  EXPECT_GE(oldest, kFrames / 2) << "some points are followed over most of the sequence";

  // The camera pans by a few pixels per frame, smoothly: the median displacement of the tracks
  // is a few pixels (not zero: the scene does move; not tens: no wild matches dominate).
  for (size_t k = 1; k < frames.size(); ++k) {
    std::vector<double> moves;
    for (const TrackedPoint& p : frames[k].tracks) moves.push_back(std::hypot(p.x - p.prev_x, p.y - p.prev_y));
    ASSERT_GT(moves.size(), 200u) << "frame " << k << " is barely tracked";
    std::nth_element(moves.begin(), moves.begin() + moves.size() / 2, moves.end());
    const double median = moves[moves.size() / 2];
    EXPECT_GT(median, 0.3) << "frame " << k;
    EXPECT_LT(median, 8.0) << "frame " << k;
  }
  std::printf("synthetic: %d frames, mean track length %.2f frames, oldest track %d frames\n", kFrames, mean_length,
              oldest);
}

}  // namespace
}  // namespace xfeat
