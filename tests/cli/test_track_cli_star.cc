// `xfeat track --star --reference-frame N` as a user runs it on TUM fr2_desk: semi-dense XFeat*
// matches to the reference in the same stream as sparse reference-frame mode, plus a confidence
// per match; the reference's points fixed per track id; a homography wherever sparse tracking
// finds one. Its own binary (and ctest entry): under emulation it alone takes minutes.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "tests/cli/track_runs.h"
#include "tests/support/emulation.h"
#include "tests/support/shared_data.h"

namespace xfeat {
namespace {

using namespace ::xfeat::testing;

// XFeat* to a reference frame: each frame a dense extraction and the refinement MLP on thousands
// of matches (all of them on the reference frame, tracked to itself), so a few frames: 3, and 2
// under emulation, where such a frame takes a minute.
TEST(TrackCliStar, ReferenceFrameModeStreamsRefinedMatchesWithConfidence) {
  XFEAT_REQUIRE_SHARED(dir, kTum);
  const int kFrames = testing::frames_for_run(3, 2);
  const std::string frames = " --reference-frame 0 --max-frames " + std::to_string(kFrames);
  const TrackRun star = run_track(dir, "--star" + frames);
  const TrackRun sparse = run_track(dir, frames);
  ASSERT_RUN_OK(star);
  ASSERT_RUN_OK(sparse);
  ASSERT_EQ(star.frames.size(), static_cast<size_t>(kFrames));
  ASSERT_EQ(sparse.frames.size(), star.frames.size());

  // The reference's points stay where they are (they are not refined): one position per id.
  std::map<TrackId, std::pair<float, float>> reference_of;
  std::map<TrackId, int32_t> age_before;  // ids of the frame before
  for (size_t k = 0; k < star.frames.size(); ++k) {
    const StreamFrame& f = star.frames[k];
    SCOPED_TRACE("frame " + std::to_string(k));
    EXPECT_EQ(f.frame, k);
    EXPECT_GT(f.tracks.size(), 500u) << "semi-dense matching finds thousands on TUM's slow motion";
    EXPECT_TRUE(f.has_confidence) << "XFeat* frames carry a confidence per match";
    size_t inliers = 0;
    std::map<TrackId, int32_t> ages;
    for (const TrackedPoint& p : f.tracks) {
      SCOPED_TRACE("track " + std::to_string(p.track_id));
      // match_star keeps matches above 0.25, which 3 decimals may round to 0.250.
      EXPECT_GE(p.confidence, 0.25f);
      EXPECT_LE(p.confidence, 1.0f);
      EXPECT_TRUE(inside_source(p.prev_x, p.prev_y)) << p.prev_x << "," << p.prev_y;
      const auto [it, first_time] = reference_of.emplace(p.track_id, std::make_pair(p.prev_x, p.prev_y));
      if (!first_time) {
        EXPECT_NEAR(p.prev_x, it->second.first, kCoordTolerance);
        EXPECT_NEAR(p.prev_y, it->second.second, kCoordTolerance);
      }
      ASSERT_TRUE(ages.emplace(p.track_id, p.age).second) << "id twice in one frame";
      const auto before = age_before.find(p.track_id);
      EXPECT_EQ(p.age, before == age_before.end() ? 1 : before->second + 1);
      inliers += p.inlier;
    }
    EXPECT_GT(inliers, f.tracks.size() / 2) << "most matches of a static scene fit the homography";
    age_before = std::move(ages);

    // A homography wherever sparse tracking finds one, fitting its inliers, and taking the image
    // centre where sparse's does within a few pixels (XFeat*'s reference ends are 1/8-cell corners,
    // a pixel or two from keypoints; towards the borders the two fits of this 3-D desk part ways).
    const StreamFrame& s = sparse.frames[k];
    if (!s.has_homography) continue;
    ASSERT_TRUE(f.has_homography);
    EXPECT_LE(max_inlier_reprojection(f), kInlierThresholdSourcePx);
    const SourcePoint a = map_point(f.homography, kTumWidth / 2, kTumHeight / 2);
    const SourcePoint b = map_point(s.homography, kTumWidth / 2, kTumHeight / 2);
    EXPECT_LT(std::hypot(a.x - b.x, a.y - b.y), 6.0);
  }

  // The binary stream carries the same frame, confidences within their 1/65535 steps. Not under
  // emulation, where this one frame would be another minute: there the binary encoding of
  // confidences is checked by tests/stream (binary_test.cc) alone.
  if (testing::running_under_emulator()) return;
  const TrackRun bin = run_track(dir, "--star --reference-frame 0 --max-frames 1 --format bin", true);
  ASSERT_RUN_OK(bin);
  ASSERT_EQ(bin.frames.size(), 1u);
  ASSERT_TRUE(bin.frames[0].has_confidence);
  ASSERT_EQ(bin.frames[0].tracks.size(), star.frames[0].tracks.size());
  for (size_t i = 0; i < bin.frames[0].tracks.size(); ++i) {
    const TrackedPoint &p = star.frames[0].tracks[i], &q = bin.frames[0].tracks[i];
    ASSERT_EQ(q.track_id, p.track_id);
    EXPECT_NEAR(q.x, p.x, kCoordTolerance);
    EXPECT_NEAR(q.prev_y, p.prev_y, kCoordTolerance);
    EXPECT_NEAR(q.confidence, p.confidence, kCoordTolerance);  // JSONL's 3 decimals
  }
}

}  // namespace
}  // namespace xfeat
