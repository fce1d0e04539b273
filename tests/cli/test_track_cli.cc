// `xfeat track` as a user runs it, on the 20 TUM fr2_desk frames: the tracker's invariants as
// they appear in the stream (ids, ages, prev_* chaining, no id reuse, source-pixel coordinates),
// JSONL and binary carrying the same frames, reference-frame mode, verification, --draw,
// --max-frames, every bad input (--star's too), and a TCP sink with a reading and a stalled
// client. XFeat* tracking (--star) has its own binary: test_track_cli_star.cc.
//
// Runs of the full sequence are shared between tests (each takes seconds); everything else uses
// --max-frames or fails before the first frame.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "platform/io/image_file.h"
#include "platform/io/npy.h"
#include "tests/cli/child_process.h"
#include "tests/cli/stream_frames.h"
#include "tests/cli/track_runs.h"
#include "tests/support/emulation.h"
#include "tests/support/run_command.h"
#include "tests/support/shared_data.h"

namespace xfeat {
namespace {

using ::xfeat::testing::count_entries;
using ::xfeat::testing::make_temp_dir;
using ::xfeat::testing::parse_jsonl_stream;
using ::xfeat::testing::path_exists;
using ::xfeat::testing::run_command;
using ::xfeat::testing::slurp;
using ::xfeat::testing::StreamFrame;
using ::xfeat::testing::TrackRun;
using ::xfeat::testing::inside_source;
using ::xfeat::testing::kCoordTolerance;
using ::xfeat::testing::kInlierThresholdSourcePx;
using ::xfeat::testing::kTum;
using ::xfeat::testing::kXfeat;
using ::xfeat::testing::max_inlier_reprojection;
using ::xfeat::testing::run_track;
using ::xfeat::testing::Clock;
using ::xfeat::testing::connect_loopback;
using ::xfeat::testing::free_loopback_port;
using ::xfeat::testing::local_port;
using ::xfeat::testing::receive_until_closed;
using ::xfeat::testing::spawn;
using ::xfeat::testing::wait_child;

// The TUM sequence has 20 frames. Under emulation (a cross build's tests under qemu, where a frame
// takes seconds; tests/support/emulation.h) the runs of the sequence stop after its first 4:
// every check below is per frame or scales with the number of frames.
constexpr int kTumSequenceFrames = 20;
const int kTumFrames = testing::frames_for_run(kTumSequenceFrames, 4);

// The full TUM sequence in each format, run once for all the tests that read it.
const TrackRun& tum_run(bool binary) {
  const std::string frames = "--max-frames " + std::to_string(kTumFrames);  // all 20, but under emulation
  static const TrackRun jsonl = run_track(testing::shared_root() + "/" + kTum, frames);
  if (!binary) return jsonl;
  static const TrackRun bin = run_track(testing::shared_root() + "/" + kTum, frames + " --format bin", true);
  return bin;
}

TEST(TrackCli, HelpDescribesEveryOption) {
  const auto r = run_command(kXfeat + " track --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option : {"--source", "--out", "--format", "--draw", "--reference-frame", "--star",
                             "--max-frames", "--top-k", "--min-cossim", "--verify", "--tracker", "--source-timeout",
                             "--quiet", "--view", "--view-fps", "--loop", "--fps"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

TEST(TrackCli, TumStreamKeepsTheTrackerInvariants) {
  XFEAT_REQUIRE_SHARED(dir, kTum);
  const TrackRun& run = tum_run(false);
  ASSERT_RUN_OK(run);
  ASSERT_EQ(run.frames.size(), static_cast<size_t>(kTumFrames));
  EXPECT_TRUE(run.frames[0].tracks.empty()) << "frame 0 has nothing to be matched to";

  struct Last {
    float x, y;
    int32_t age;
  };
  std::map<TrackId, Last> previous;  // ids of frame k - 1
  std::set<TrackId> ever;            // ids of frames before k
  TrackId max_id = 0;
  int continued = 0, started = 0, non_inliers = 0;
  for (size_t k = 0; k < run.frames.size(); ++k) {
    const StreamFrame& f = run.frames[k];
    EXPECT_EQ(f.frame, k);
    EXPECT_FALSE(f.has_homography) << "frame-to-frame mode reports no homography, frame " << k;
    if (k > 0) {
      EXPECT_GT(f.t_capture_us, run.frames[k - 1].t_capture_us) << "frame " << k;
      EXPECT_GT(f.tracks.size(), 500u) << "frame " << k << " is barely tracked";
    }
    std::map<TrackId, Last> current;
    TrackId frame_max_id = max_id;
    for (const TrackedPoint& p : f.tracks) {
      SCOPED_TRACE("frame " + std::to_string(k) + ", track " + std::to_string(p.track_id));
      ASSERT_TRUE(current.emplace(p.track_id, Last{p.x, p.y, p.age}).second) << "id twice in one frame";
      EXPECT_TRUE(inside_source(p.x, p.y)) << p.x << "," << p.y;
      EXPECT_TRUE(inside_source(p.prev_x, p.prev_y)) << p.prev_x << "," << p.prev_y;
      non_inliers += !p.inlier;
      const auto before = previous.find(p.track_id);
      if (before != previous.end()) {
        ++continued;
        EXPECT_EQ(p.age, before->second.age + 1);
        EXPECT_NEAR(p.prev_x, before->second.x, kCoordTolerance) << "prev_x is its x of the frame before";
        EXPECT_NEAR(p.prev_y, before->second.y, kCoordTolerance) << "prev_y is its y of the frame before";
      } else {
        ++started;
        EXPECT_EQ(ever.count(p.track_id), 0u) << "an id that disappeared came back";
        EXPECT_EQ(p.age, 1) << "a new track has age 1";
        if (!ever.empty()) {
          EXPECT_GT(p.track_id, max_id) << "new ids come from a monotonic counter";
        }
      }
      frame_max_id = std::max(frame_max_id, p.track_id);
    }
    for (const auto& [id, last] : current) ever.insert(id);
    max_id = frame_max_id;
    previous = std::move(current);
  }
  // Over 10000 in the 19 matched frames of the whole sequence, the same share of fewer frames.
  EXPECT_GT(continued, 10000 * (kTumFrames - 1) / (kTumSequenceFrames - 1)) << "tracks do continue across frames";
  EXPECT_GT(started, 1000);
  EXPECT_EQ(non_inliers, 0) << "without --verify every match is flagged an inlier";
  EXPECT_NE(run.result.err.find(std::to_string(kTumFrames) + " frames"), std::string::npos)
      << "the summary: " << run.result.err;
}

TEST(TrackCli, BinaryStreamCarriesTheSameFramesAsJsonl) {
  XFEAT_REQUIRE_SHARED(dir, kTum);
  const TrackRun& text = tum_run(false);
  const TrackRun& bin = tum_run(true);
  ASSERT_RUN_OK(text);
  ASSERT_RUN_OK(bin);
  ASSERT_EQ(bin.frames.size(), text.frames.size());
  for (size_t k = 0; k < bin.frames.size(); ++k) {
    const StreamFrame &a = text.frames[k], &b = bin.frames[k];
    SCOPED_TRACE("frame " + std::to_string(k));
    EXPECT_EQ(b.frame, a.frame);
    EXPECT_EQ(b.t_capture_us, a.t_capture_us);
    EXPECT_EQ(b.has_homography, a.has_homography);
    ASSERT_EQ(b.tracks.size(), a.tracks.size());
    for (size_t i = 0; i < a.tracks.size(); ++i) {
      const TrackedPoint &p = a.tracks[i], &q = b.tracks[i];
      ASSERT_EQ(q.track_id, p.track_id) << "record " << i;
      EXPECT_NEAR(q.x, p.x, kCoordTolerance);
      EXPECT_NEAR(q.y, p.y, kCoordTolerance);
      EXPECT_NEAR(q.prev_x, p.prev_x, kCoordTolerance);
      EXPECT_NEAR(q.prev_y, p.prev_y, kCoordTolerance);
      EXPECT_EQ(q.age, p.age);
      EXPECT_EQ(q.inlier, p.inlier);
    }
  }
}

TEST(TrackCli, ReferenceFrameModeReportsHomographiesAndFixedReferencePoints) {
  XFEAT_REQUIRE_SHARED(dir, kTum);
  XFEAT_REQUIRE_SHARED(first, "data/tum_fr2_desk/1311868169.163498.png");
  const int kFrames = testing::frames_for_run(10, 4);
  const TrackRun run = run_track(dir, "--reference-frame 0 --max-frames " + std::to_string(kFrames));
  ASSERT_RUN_OK(run);
  ASSERT_EQ(run.frames.size(), static_cast<size_t>(kFrames));

  // The reference's keypoints, as `xfeat extract` reports them (source pixels).
  const std::string features = make_temp_dir("reference");
  const auto ex = run_command(kXfeat + " extract " + first + " --out " + features);
  ASSERT_EQ(ex.exit_code, 0) << ex.err;
  io::NpyArray kp;
  ASSERT_TRUE(io::read_npy(features + "/keypoints.npy", &kp).is_ok());
  std::vector<std::pair<float, float>> reference;
  for (int64_t i = 0; i < kp.shape[0]; ++i) reference.emplace_back(kp.f32[2 * i], kp.f32[2 * i + 1]);
  std::sort(reference.begin(), reference.end());
  auto is_reference_keypoint = [&](float x, float y) {
    auto it = std::lower_bound(reference.begin(), reference.end(), std::make_pair(x - 2 * kCoordTolerance, -1.0f));
    for (; it != reference.end() && it->first <= x + 2 * kCoordTolerance; ++it)
      if (std::fabs(it->second - y) <= 2 * kCoordTolerance) return true;
    return false;
  };

  int with_homography = 0;
  std::map<TrackId, std::pair<float, float>> anchor;  // id -> its reference position
  for (const StreamFrame& f : run.frames) {
    SCOPED_TRACE("frame " + std::to_string(f.frame));
    with_homography += f.has_homography;
    if (f.has_homography) {
      EXPECT_TRUE(std::isfinite(f.homography[0]) && std::isfinite(f.homography[8]));
      EXPECT_NE(f.homography[8], 0.0);
      EXPECT_LE(max_inlier_reprojection(f), kInlierThresholdSourcePx) << "H maps source pixels, as the points";
    }
    EXPECT_GT(f.tracks.size(), 100u);
    for (const TrackedPoint& p : f.tracks) {
      const auto [it, first_time] = anchor.emplace(p.track_id, std::make_pair(p.prev_x, p.prev_y));
      if (first_time) {
        EXPECT_TRUE(is_reference_keypoint(p.prev_x, p.prev_y))
            << "track " << p.track_id << ": prev " << p.prev_x << "," << p.prev_y << " is no reference keypoint";
      } else {
        EXPECT_NEAR(p.prev_x, it->second.first, kCoordTolerance) << "track " << p.track_id;
        EXPECT_NEAR(p.prev_y, it->second.second, kCoordTolerance) << "track " << p.track_id;
      }
    }
  }
  EXPECT_GE(with_homography, kFrames * 8 / 10) << "TUM's slow motion gives a homography on most frames";
}

void expect_some_inliers(const std::string& model) {
  XFEAT_REQUIRE_SHARED(dir, kTum);
  const int frames = testing::frames_for_run(5, 3);  // frame 0 has no matches: 4 (2) matched frames
  // The mnn tracker flags outliers; the lk tracker drops them (TrackCli.LkTrackerIsTheDefault...).
  const TrackRun run = run_track(dir, "--tracker mnn --verify " + model + " --max-frames " + std::to_string(frames));
  ASSERT_RUN_OK(run);
  ASSERT_EQ(run.frames.size(), static_cast<size_t>(frames));
  size_t inliers = 0, total = 0;
  for (const StreamFrame& f : run.frames) {
    for (const TrackedPoint& p : f.tracks) inliers += p.inlier;
    total += f.tracks.size();
  }
  ASSERT_GT(total, 1000u);
  EXPECT_GT(inliers, total / 2) << model << ": most matches of a static scene fit the model";
  EXPECT_LT(inliers, total) << model << ": some matches are rejected";
}

// `--tracker mnn` is the published matcher: on the golden pair tum_00 -> tum_05 (480x360, nothing
// resized) its one matched frame is the golden MNN match set, as keypoint-position pairs (>= 99% in
// common, the golden README's tolerance for a faithful port). Byte-identity of the whole TUM stream
// with the code before the lk tracker was checked by hand (bench/README.md, Tracking cost).
TEST(TrackCli, MnnTrackerReportsTheGoldenMnnMatches) {
  XFEAT_REQUIRE_SHARED(a_pgm, "golden/tum_00.pgm");
  XFEAT_REQUIRE_SHARED(b_pgm, "golden/tum_05.pgm");
  XFEAT_REQUIRE_SHARED(matches_path, "golden/tum_00__tum_05/mnn_matches.npy");
  const std::string root = testing::shared_root() + "/golden/";
  io::NpyArray k0, k1, golden;
  ASSERT_TRUE(io::read_npy(root + "tum_00/keypoints.npy", &k0).is_ok());
  ASSERT_TRUE(io::read_npy(root + "tum_05/keypoints.npy", &k1).is_ok());
  ASSERT_TRUE(io::read_npy(matches_path, &golden).is_ok());
  const std::string dir = make_temp_dir("golden_pair");
  ASSERT_EQ(run_command("cp " + a_pgm + " " + dir + "/0.pgm && cp " + b_pgm + " " + dir + "/1.pgm").exit_code, 0);
  const TrackRun run = run_track(dir, "--tracker mnn");
  ASSERT_RUN_OK(run);
  ASSERT_EQ(run.frames.size(), 2u);
  std::set<std::tuple<long, long, long, long>> got;  // positions in thousandths, as the stream has them
  auto milli = [](double v) { return std::lround(v * 1000); };
  for (const TrackedPoint& p : run.frames[1].tracks) got.emplace(milli(p.prev_x), milli(p.prev_y), milli(p.x), milli(p.y));
  int found = 0;
  const int64_t n = golden.shape[0];
  for (int64_t m = 0; m < n; ++m) {
    const int i = golden.i32[2 * m], j = golden.i32[2 * m + 1];
    found += got.count({milli(k0.f32[2 * i]), milli(k0.f32[2 * i + 1]), milli(k1.f32[2 * j]), milli(k1.f32[2 * j + 1])});
  }
  EXPECT_GE(found, 0.99 * n) << found << " of " << n << " golden matches";
  EXPECT_LE(std::abs(static_cast<long>(got.size()) - n), 0.01 * n) << got.size() << " matches, golden " << n;
}

// Without --tracker the tracks are Lucas–Kanade's: sub-pixel positions, outliers dropped (every
// point reported is an inlier, also under --verify), and a track continues from its own position.
TEST(TrackCli, LkTrackerIsTheDefaultAndDropsOutliers) {
  XFEAT_REQUIRE_SHARED(dir, kTum);
  const int frames = testing::frames_for_run(5, 3);
  const TrackRun run = run_track(dir, "--verify homography --max-frames " + std::to_string(frames));
  ASSERT_RUN_OK(run);
  ASSERT_EQ(run.frames.size(), static_cast<size_t>(frames));
  size_t total = 0, sub_pixel = 0;
  for (const StreamFrame& f : run.frames) {
    for (const TrackedPoint& p : f.tracks) {
      EXPECT_TRUE(p.inlier);
      EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
      // TUM's 640x480 is 4/3 of the 480x360 frame: keypoints sit on multiples of 4/3.
      const double fx = p.x * 0.75 - std::round(p.x * 0.75);
      sub_pixel += std::fabs(fx) > 0.01;
    }
    total += f.tracks.size();
  }
  ASSERT_GT(total, 1000u);
  EXPECT_GT(sub_pixel, total / 2) << "refined positions are not the keypoints' pixels";
  const auto bad = run_command(kXfeat + " track --source images:" + dir + " --tracker lk --reference-frame 0");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--tracker mnn"), std::string::npos) << bad.err;
  const auto unknown = run_command(kXfeat + " track --source images:" + dir + " --tracker klt");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.err.find("lk or mnn"), std::string::npos) << unknown.err;
}

TEST(TrackCli, VerifyHomographyFlagsInliers) { expect_some_inliers("homography"); }
TEST(TrackCli, VerifyFundamentalFlagsInliers) { expect_some_inliers("fundamental"); }

TEST(TrackCli, DrawWritesOneReadablePngPerFrame) {
  XFEAT_REQUIRE_SHARED(dir, kTum);
  const std::string draw = make_temp_dir("draw") + "/pictures";  // created by the command
  const TrackRun run = run_track(dir, "--max-frames 4 --draw " + draw);
  ASSERT_RUN_OK(run);
  ASSERT_EQ(run.frames.size(), 4u);
  EXPECT_EQ(count_entries(draw), 4) << "one PNG per frame and nothing else";
  for (int k = 0; k < 4; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/frame_%06d.png", k);
    image::GrayImage img;
    const Status s = io::read_gray_image(draw + name, &img);
    ASSERT_TRUE(s.is_ok()) << s.message();
    EXPECT_GT(img.width, 0);
    EXPECT_GT(img.height, 0);
  }
}

TEST(TrackCli, MaxFramesStopsEarly) {
  XFEAT_REQUIRE_SHARED(dir, kTum);
  const TrackRun run = run_track(dir, "--max-frames 3");
  ASSERT_RUN_OK(run);
  ASSERT_EQ(run.frames.size(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(run.frames[k].frame, k);
  EXPECT_NE(run.result.err.find("3 frames"), std::string::npos) << run.result.err;
}

// --- bad input --------------------------------------------------------------------------------

// A small valid grey image (any texture does: the command resizes it).
void write_test_pgm(const std::string& path) {
  constexpr int kW = 96, kH = 72;
  std::ofstream f(path, std::ios::binary);
  f << "P5\n" << kW << " " << kH << "\n255\n";
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) f.put(static_cast<char>(((x / 8 + y / 8) % 2) * 160 + (x * 7 + y * 13) % 64));
}

// --loop starts a file source over (one image here: every frame is it), --fps paces it, and
// --view serves while tracking, then reports in the summary.
TEST(TrackCli, LoopStartsOverAndTheViewReportsInTheSummary) {
  const std::string tmp = make_temp_dir("track_loop");
  write_test_pgm(tmp + "/a.pgm");
  const TrackRun run = run_track(tmp, "--loop --max-frames 3 --fps 50 --view 127.0.0.1:0");
  ASSERT_RUN_OK(run);
  ASSERT_EQ(run.frames.size(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(run.frames[k].frame, k);
  EXPECT_NE(run.result.err.find("live view at http://127.0.0.1:"), std::string::npos) << run.result.err;
  EXPECT_NE(run.result.err.find("lost by slow clients"), std::string::npos) << run.result.err;
  EXPECT_NE(run.result.err.find("us per frame on the tracking thread"), std::string::npos) << run.result.err;
}

struct BadInput {
  std::string what;
  std::string args;      // after `xfeat track`
  std::string expected;  // must appear in stderr
  std::string out;       // the --out file that must not exist afterwards ("" = not a file sink)
};

TEST(TrackCli, BadInputIsAClearErrorBeforeAnyOutput) {
  const std::string tmp = make_temp_dir("track_bad");
  const std::string good = tmp + "/good", empty = tmp + "/empty", out = tmp + "/out.jsonl";
  ASSERT_EQ(run_command("mkdir " + good + " " + empty).exit_code, 0);
  write_test_pgm(good + "/a.pgm");
  const std::string source = " --source images:" + good;
  const std::vector<BadInput> cases = {
      {"missing directory", "--source images:" + tmp + "/missing --out " + out, tmp + "/missing", out},
      {"empty directory", "--source images:" + empty + " --out " + out, empty, out},
      {"unknown scheme", "--source foo:bar --out " + out, "foo:bar", out},
      {"bad host", source + " --out tcp://256.1.1.1:9", "tcp://256.1.1.1:9", ""},
      {"bad port", source + " --out tcp://127.0.0.1:99999", "tcp://127.0.0.1:99999", ""},
      {"unwritable path", source + " --out /nonexistent/dir/out.jsonl", "/nonexistent/dir/out.jsonl",
       "/nonexistent/dir/out.jsonl"},
      {"unknown format", source + " --format xml --out " + out, "'xml'", out},
      {"unknown model", source + " --verify affine --out " + out, "'affine'", out},
      {"star without a reference frame", source + " --star --out " + out, "--reference-frame", out},
      {"star with top-k", source + " --star --reference-frame 0 --top-k 100 --out " + out, "--top-k", out},
      {"bad view address", source + " --view localhost: --out " + out, "--view 'localhost:'", out},
      {"view rate without a view", source + " --view-fps 5 --out " + out, "--view-fps", out},
  };
  for (const BadInput& c : cases) {
    SCOPED_TRACE(c.what + ": xfeat track " + c.args);
    const auto r = run_command(kXfeat + " track " + c.args + " --quiet");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("xfeat track: error:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << "the message names " << c.expected << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    if (!c.out.empty()) {
      EXPECT_FALSE(path_exists(c.out)) << "a run that failed before frame 0 left " << c.out;
    }
  }
}

TEST(TrackCli, MissingCameraIsNamed) {
  if (path_exists("/dev/video0")) GTEST_SKIP() << "/dev/video0 exists on this machine";
  const std::string out = make_temp_dir("track_v4l2") + "/out.jsonl";
  const auto r = run_command(kXfeat + " track --source v4l2:/dev/video0 --quiet --out " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("xfeat track: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/dev/video0"), std::string::npos) << r.err;
  EXPECT_FALSE(path_exists(out));
}

TEST(TrackCli, UnreadableImageMidSequenceNamesTheFile) {
  const std::string dir = make_temp_dir("track_unreadable");
  write_test_pgm(dir + "/a.pgm");  // frame 0 is fine
  ASSERT_EQ(run_command("printf 'not an image' > " + dir + "/x.png").exit_code, 0);
  const std::string out = make_temp_dir("track_unreadable_out") + "/out.jsonl";
  const auto r = run_command(kXfeat + " track --source images:" + dir + " --quiet --out " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("xfeat track: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(dir + "/x.png"), std::string::npos) << "the message names the file: " << r.err;
  // Frame 0 was streamed before the failure: it stays, whole.
  std::vector<StreamFrame> frames;
  std::string error;
  EXPECT_TRUE(parse_jsonl_stream(slurp(out), &frames, &error)) << error;
  EXPECT_EQ(frames.size(), 1u);
}

TEST(TrackCli, UnreadableFirstImageNamesTheFile) {
  const std::string dir = make_temp_dir("track_unreadable_first");
  ASSERT_EQ(run_command("printf 'not an image' > " + dir + "/x.png").exit_code, 0);
  const auto r = run_command(kXfeat + " track --source images:" + dir + " --quiet --out -");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("xfeat track: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(dir + "/x.png"), std::string::npos) << "the message names the file: " << r.err;
  EXPECT_TRUE(r.out.empty()) << "nothing on the stream: " << r.out;
}

// DISABLED until cli/track_command.cc checks the first frame (or the --draw directory) before
// it creates outputs: today a directory whose first image is unreadable leaves an empty --out
// file, and any source error leaves the --draw directory it created.
TEST(TrackCli, FailureBeforeTheFirstFrameCreatesNoOutput) {
  const std::string dir = make_temp_dir("track_first_bad");
  ASSERT_EQ(run_command("printf 'not an image' > " + dir + "/x.png").exit_code, 0);
  const std::string tmp = make_temp_dir("track_first_bad_out");
  const std::string out = tmp + "/out.jsonl", draw = tmp + "/draw";
  auto r = run_command(kXfeat + " track --source images:" + dir + " --quiet --out " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(dir + "/x.png"), std::string::npos) << r.err;
  EXPECT_FALSE(path_exists(out)) << "an unreadable first image leaves no (empty) output file";
  r = run_command(kXfeat + " track --source images:" + tmp + "/missing --quiet --out " + out + " --draw " + draw);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(path_exists(draw)) << "a source that cannot open leaves no --draw directory";
}

// --- TCP sink ---------------------------------------------------------------------------------

// Under emulation a frame takes seconds, not milliseconds: the limit grows with it.
const auto kChildLimit = std::chrono::seconds(testing::frames_for_run(60, 600));

struct TcpRun {
  int exit_code = -1;
  bool killed = false;
  std::string err;        // the command's stderr
  std::string received;   // everything the reading client got
  int reader_port = -1, stalled_port = -1;  // the clients' local ports (their peer names)
};

// `xfeat track --out tcp://127.0.0.1:PORT` with a client that reads everything and one that
// connects and never reads. Clients connect as soon as the sink listens (it says so on stderr).
bool run_tcp_track(const std::string& dir, TcpRun* run) {
  for (int attempt = 0; attempt < 5; ++attempt) {
    const int port = free_loopback_port();
    if (port <= 0) continue;
    const std::string err_path = make_temp_dir("track_tcp") + "/stderr";
    const std::string listening = "tcp://127.0.0.1:" + std::to_string(port) + ": listening";
    const pid_t pid = spawn({kXfeat, "track", "--source", "images:" + dir, "--out",
                             "tcp://127.0.0.1:" + std::to_string(port), "--quiet", "--max-frames",
                             std::to_string(kTumFrames)},
                            err_path);
    if (pid < 0) return false;
    const auto deadline = Clock::now() + kChildLimit;

    // Wait for the listening socket (or the child's end: a port someone took meanwhile).
    bool up = false, exited = false;
    while (!up && !exited && Clock::now() < deadline) {
      up = slurp(err_path).find(listening) != std::string::npos;
      int status = 0;
      exited = !up && ::waitpid(pid, &status, WNOHANG) == pid;
      if (!up && !exited) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (exited) {
      if (slurp(err_path).find("cannot listen") != std::string::npos) continue;  // port taken: retry
      run->err = slurp(err_path);
      return false;
    }

    std::thread reader([&] {
      int fd = -1;
      while (fd < 0 && Clock::now() < deadline) {
        fd = connect_loopback(port, 0);
        if (fd < 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      if (fd < 0) return;
      run->reader_port = local_port(fd);
      // Until the sink closes the connection at the end of the run, however slow the frames come.
      receive_until_closed(fd, deadline, [&](const char* bytes, size_t n) { run->received.append(bytes, n); });
      ::close(fd);
    });
    int stalled = -1;
    while (stalled < 0 && Clock::now() < deadline) {
      stalled = connect_loopback(port, 4096);
      if (stalled < 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    run->stalled_port = stalled >= 0 ? local_port(stalled) : -1;
    run->exit_code = wait_child(pid, deadline, &run->killed);
    if (stalled >= 0) ::close(stalled);  // never read a byte
    reader.join();
    run->err = slurp(err_path);
    return true;
  }
  return false;
}

struct ClientLine {
  uint64_t sent = 0, lost = 0;
  bool found = false;
};

// The first line of `err` that `line` matches, its two groups the frames sent and lost.
ClientLine client_counts(const std::string& err, const std::regex& line) {
  ClientLine c;
  std::smatch m;
  if (std::regex_search(err, m, line)) {
    c.found = true;
    c.sent = std::stoull(m[1]);
    c.lost = std::stoull(m[2]);
  }
  return c;
}

// "  client N 127.0.0.1:PORT: S sent, L lost" of the final summary.
ClientLine summary_for(const std::string& err, int port) {
  return client_counts(err, std::regex("client [0-9]+ 127\\.0\\.0\\.1:" + std::to_string(port) +
                                       ": ([0-9]+) sent, ([0-9]+) lost"));
}

TEST(TrackCli, TcpReadingClientGetsWholeFramesWhileAStalledOneNeverBlocks) {
  XFEAT_REQUIRE_SHARED(dir, kTum);
  TcpRun run;
  ASSERT_TRUE(run_tcp_track(dir, &run)) << "could not start the TCP run: " << run.err;
  ASSERT_FALSE(run.killed) << "xfeat track hung (killed after " << kChildLimit.count() << " s): " << run.err;
  EXPECT_EQ(run.exit_code, 0) << run.err;
  ASSERT_GT(run.reader_port, 0) << "the reading client never connected";
  ASSERT_GT(run.stalled_port, 0) << "the stalled client never connected";

  std::vector<StreamFrame> frames;
  std::string error;
  ASSERT_TRUE(parse_jsonl_stream(run.received, &frames, &error)) << error;
  // A client that connects late starts on a whole frame; from there it misses none.
  ASSERT_FALSE(frames.empty()) << run.err;
  EXPECT_EQ(frames.back().frame, static_cast<uint64_t>(kTumFrames - 1)) << "the reader got the last frame";
  for (size_t i = 1; i < frames.size(); ++i) EXPECT_EQ(frames[i].frame, frames[i - 1].frame + 1) << "no gap";
  EXPECT_NE(run.err.find(std::to_string(kTumFrames) + " frames in"), std::string::npos) << run.err;
  std::printf("reader received frames %llu..%llu\n", static_cast<unsigned long long>(frames.front().frame),
              static_cast<unsigned long long>(frames.back().frame));
}

// The summary's per-client line; for a client the sink evicted (it stopped reading for 5 s,
// likely under emulation), its eviction line, which carries the same counts.
ClientLine evicted_or_summary_for(const std::string& err, int port) {
  const ClientLine c = summary_for(err, port);
  if (c.found) return c;
  return client_counts(err, std::regex("client [0-9]+ \\(127\\.0\\.0\\.1:" + std::to_string(port) +
                                       "\\) evicted \\(.*\\) after ([0-9]+) frames sent, ([0-9]+) dropped"));
}

TEST(TrackCli, TcpSummaryReportsEachClientsLosses) {
  XFEAT_REQUIRE_SHARED(dir, kTum);
  TcpRun run;
  ASSERT_TRUE(run_tcp_track(dir, &run)) << "could not start the TCP run: " << run.err;
  ASSERT_FALSE(run.killed) << run.err;
  std::vector<StreamFrame> frames;
  std::string error;
  ASSERT_TRUE(parse_jsonl_stream(run.received, &frames, &error)) << error;
  const ClientLine reader = summary_for(run.err, run.reader_port);
  const ClientLine stalled = evicted_or_summary_for(run.err, run.stalled_port);
  ASSERT_TRUE(reader.found) << "no summary line for the reading client: " << run.err;
  ASSERT_TRUE(stalled.found) << "no summary line for the stalled client: " << run.err;
  EXPECT_EQ(reader.sent, frames.size());
  EXPECT_EQ(reader.lost, 0u);
  // 20 TUM frames (~2.4 MB of JSONL) fit in the sink's 1 MiB queue plus the kernel's socket
  // buffers, so the stalled client may lose none here; bench/stream_stall_check.sh streams
  // enough to make it lose frames. Every frame since it connected is either sent or lost.
  EXPECT_LE(stalled.sent + stalled.lost, static_cast<uint64_t>(kTumFrames));
  EXPECT_GT(stalled.sent + stalled.lost, 0u);
}

}  // namespace
}  // namespace xfeat
