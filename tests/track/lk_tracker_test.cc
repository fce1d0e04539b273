// Lucas–Kanade tracking: the pyramid, the refinement kernel on exact sub-pixel shifts (with an
// exposure change), and LkTracker on rendered sequences with exact ground truth, including the bad
// inputs a camera gives (changing size, black, saturated and repeated frames, a cut, points leaving
// the view): no crash, no NaN, tracks end or restart cleanly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "runtime/kernels/generic/kernels.h"
#include "runtime/threads/thread_pool.h"
#include "runtime/track/image_pyramid.h"
#include "runtime/track/lk_tracker.h"
#include "tests/track/textured_scene.h"

namespace xfeat {
namespace {

using testing::canvas_to_frame;
using testing::TexturedScene;

constexpr int kW = 480, kH = 360, kPoints = 1500;

LkTrackerOptions small_options() {
  LkTrackerOptions o;
  o.capacity = 2048;
  o.max_tracks = 2048;
  return o;
}

TEST(ImagePyramid, LevelsHalveAndReplicateTheBorder) {  // and a flat frame has no gradient
  image::GrayImage img;
  img.width = 37, img.height = 21;
  img.pixels.assign(37 * 21, 77);
  ImagePyramid pyramid(64, 48, 4, 13);
  ASSERT_TRUE(pyramid.build(image::view_of(img)).is_ok());
  const int widths[4] = {37, 19, 10, 5}, heights[4] = {21, 11, 6, 3};
  for (int l = 0; l < 4; ++l) {
    const kernels::LkPlane& p = pyramid.level(l);
    EXPECT_EQ(p.width, widths[l]);
    EXPECT_EQ(p.height, heights[l]);
    for (int y = -p.pad; y < p.height + p.pad; ++y)
      for (int x = -p.pad; x < p.width + p.pad; ++x) ASSERT_NEAR(p.data[y * p.stride + x], 77.0f, 1e-4f) << l;
    for (int y = 1 - p.pad; y < p.height + p.pad - 1; ++y)  // the gradients' extent
      for (int x = 1 - p.pad; x < p.width + p.pad - 1; ++x) {
        ASSERT_NEAR(p.gx[y * p.stride + x], 0.0f, 1e-4f) << l;
        ASSERT_NEAR(p.gy[y * p.stride + x], 0.0f, 1e-4f) << l;
      }
  }
  img.width = 65;
  img.pixels.assign(65 * 21, 0);
  EXPECT_FALSE(pyramid.build(image::view_of(img)).is_ok());  // larger than planned
}

TEST(ImagePyramid, SameLevelsAtEveryThreadCount) {  // built by rows over a pool; odd sizes halve unevenly
  TexturedScene scene(4, 0);
  image::GrayImage img;
  scene.render(canvas_to_frame(0, 0), 301, 203, &img);
  ImagePyramid alone(301, 203, 4, 12), split(301, 203, 4, 12);
  ASSERT_TRUE(alone.build(image::view_of(img)).is_ok());
  ThreadPool pool(3);
  ASSERT_TRUE(split.build(image::view_of(img), &pool).is_ok());
  for (int l = 0; l < 4; ++l) {
    const kernels::LkPlane &a = alone.level(l), &b = split.level(l);
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    for (int y = 1 - a.pad; y < a.height + a.pad - 1; ++y) {
      const ptrdiff_t o = static_cast<ptrdiff_t>(y) * a.stride + 1 - a.pad;
      const size_t bytes = sizeof(float) * (a.width + 2 * a.pad - 2);
      ASSERT_EQ(std::memcmp(a.data + o, b.data + o, bytes), 0) << "level " << l << " row " << y;
      ASSERT_EQ(std::memcmp(a.gx + o, b.gx + o, bytes), 0) << "level " << l << " row " << y;
      ASSERT_EQ(std::memcmp(a.gy + o, b.gy + o, bytes), 0) << "level " << l << " row " << y;
    }
  }
}

// One point refined between two renderings a known sub-pixel shift apart.
TEST(LkRefine, FindsASubPixelShiftUnderAnExposureChange) {
  TexturedScene scene(3, 0);
  image::GrayImage a, b;
  scene.render(canvas_to_frame(0, 0), kW, kH, &a);
  const double sx = 2.37, sy = -1.61;
  scene.render(canvas_to_frame(sx, sy), kW, kH, &b, 0.8f, 20.0f);  // no clipping: 255 -> 224
  ImagePyramid pa(kW, kH, 3, kernels::lk_required_pad(7)), pb(kW, kH, 3, kernels::lk_required_pad(7));
  ASSERT_TRUE(pa.build(image::view_of(a)).is_ok());
  ASSERT_TRUE(pb.build(image::view_of(b)).is_ok());
  std::vector<float> scratch(kernels::lk_template_scratch_floats(7));
  kernels::LkParams params;
  params.half_window = 7;
  int checked = 0;
  for (float y = 40.25f; y < kH - 40; y += 37.0f)
    for (float x = 40.5f; x < kW - 40; x += 41.0f) {
      kernels::LkTemplate t;
      kernels::f32_lk_template__generic(pa.level(0), x, y, 7, scratch.data(), &t);
      if (t.degenerate) continue;
      kernels::LkResult r;
      kernels::f32_lk_iterate__generic(pb.level(0), t, x, y, params, &r);
      EXPECT_EQ(r.status, kernels::kLkConverged);
      EXPECT_NEAR(r.x, x + sx, 0.05) << x << "," << y;
      EXPECT_NEAR(r.y, y + sy, 0.05) << x << "," << y;
      EXPECT_GT(r.correlation, 0.98f);
      ++checked;
    }
  EXPECT_GT(checked, 50);
}

TEST(LkRefine, AFlatTemplateIsDegenerate) {
  image::GrayImage flat;
  flat.width = kW, flat.height = kH;
  flat.pixels.assign(kW * kH, 0);
  ImagePyramid p(kW, kH, 1, kernels::lk_required_pad(10));
  ASSERT_TRUE(p.build(image::view_of(flat)).is_ok());
  kernels::LkTemplate t;
  std::vector<float> scratch(kernels::lk_template_scratch_floats(10));
  kernels::f32_lk_template__generic(p.level(0), 100.5f, 80.25f, 10, scratch.data(), &t);
  EXPECT_TRUE(t.degenerate);
  kernels::LkResult r;
  kernels::f32_lk_iterate__generic(p.level(0), t, 100.5f, 80.25f, kernels::LkParams(), &r);
  EXPECT_EQ(r.status, kernels::kLkDegenerate);
  EXPECT_EQ(r.x, 100.5f);
}

// Runs the tracker over frames rendered under hs[t] and checks every reported point against the
// ground truth: its position is where its previous position moved, within tolerance_px.
struct RunStats {
  int reported = 0, frames_with_points = 0;
  int off_by_a_pixel = 0;  // points more than 1 px from the truth
  double worst_error = 0;
  std::map<uint64_t, int> lengths;  // frames each id was reported in
};

void check_frame(const TrackFrame& out, const Eigen::Matrix3d& h_prev, const Eigen::Matrix3d& h_cur, int w, int h,
                 RunStats* stats) {
  const Eigen::Matrix3d g = h_cur * h_prev.inverse();
  std::set<uint64_t> ids;
  for (int k = 0; k < out.count; ++k) {
    const TrackedPoint& p = out.points[k];
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.prev_x) && std::isfinite(p.prev_y));
    ASSERT_GE(p.x, 0.0f);
    ASSERT_GE(p.y, 0.0f);
    ASSERT_LE(p.x, w - 1.0f);
    ASSERT_LE(p.y, h - 1.0f);
    ASSERT_TRUE(ids.insert(static_cast<uint64_t>(p.track_id)).second) << "id twice in a frame";
    const Eigen::Vector3d q = g * Eigen::Vector3d(p.prev_x, p.prev_y, 1);
    const double e = std::hypot(q.x() / q.z() - p.x, q.y() / q.z() - p.y);
    stats->worst_error = std::max(stats->worst_error, e);
    stats->off_by_a_pixel += e > 1.0;
    ++stats->lengths[static_cast<uint64_t>(p.track_id)];
  }
  stats->reported += out.count;
  stats->frames_with_points += out.count > 0;
}

TEST(LkTracker, TracksSmoothMotionToASmallFractionOfAPixel) {
  TexturedScene scene(5, kPoints);
  LkTracker tracker(small_options());
  TrackFrame out(tracker.capacity());
  Features f(tracker.capacity());
  image::GrayImage img;
  RunStats stats;
  Eigen::Matrix3d prev;
  constexpr int kFrames = 12;
  for (int t = 0; t < kFrames; ++t) {
    const Eigen::Matrix3d h = canvas_to_frame(3.3 * t, -1.7 * t, 0.01 * t);
    scene.render(h, kW, kH, &img);
    scene.features(h, kW, kH, &f);
    ASSERT_TRUE(tracker.update(f, image::view_of(img), &out).is_ok());
    EXPECT_EQ(out.frame, static_cast<uint64_t>(t));
    if (t == 0) {
      EXPECT_EQ(out.count, 0);
    }
    if (t > 0) check_frame(out, prev, h, kW, kH, &stats);
    prev = h;
  }
  EXPECT_LT(stats.worst_error, 0.25);
  EXPECT_GT(stats.reported, 600 * (kFrames - 1));
  int long_tracks = 0;  // tracks followed through every frame keep their id
  for (const auto& [id, n] : stats.lengths) long_tracks += n == kFrames - 1;
  EXPECT_GT(long_tracks, 500);
  EXPECT_EQ(tracker.next_track_id(), stats.lengths.size());
}

TEST(LkTracker, RefindsTracksAfterAJumpAndEndsThemAtACut) {
  TexturedScene scene(7, kPoints), other(8, kPoints);
  LkTracker tracker(small_options());
  TrackFrame out(tracker.capacity());
  Features f(tracker.capacity());
  image::GrayImage img;
  // 0 -> 1: a 40 px jump, beyond the pyramid's reach from a zero-motion prediction: recovered by
  // the global match. 1 -> 2: a cut to another scene: nothing continues.
  const Eigen::Matrix3d h0 = canvas_to_frame(0, 0), h1 = canvas_to_frame(40, 25);
  RunStats stats;
  scene.render(h0, kW, kH, &img);
  scene.features(h0, kW, kH, &f);
  ASSERT_TRUE(tracker.update(f, image::view_of(img), &out).is_ok());
  scene.render(h1, kW, kH, &img);
  scene.features(h1, kW, kH, &f);
  ASSERT_TRUE(tracker.update(f, image::view_of(img), &out).is_ok());
  check_frame(out, h0, h1, kW, kH, &stats);
  EXPECT_GT(out.count, 500);
  // A jump at the edge of the pyramid's reach leaves a few tracks on a wrong optimum that the
  // patch checks and the epipolar RANSAC (a shift along the motion is epipolar) cannot tell.
  std::printf("[ jump     ] %d tracked, %d off by more than 1 px, worst %.2f px\n", out.count, stats.off_by_a_pixel,
              stats.worst_error);
  EXPECT_LT(stats.off_by_a_pixel, out.count / 50);

  other.render(h1, kW, kH, &img);
  other.features(h1, kW, kH, &f);
  ASSERT_TRUE(tracker.update(f, image::view_of(img), &out).is_ok());
  EXPECT_LT(out.count, 10);  // a few chance survivors at most; new tracks start on the new scene
  EXPECT_GT(tracker.live_tracks(), 500);
}

// The refinements split over a pool: the same tracks, bit for bit, as on the calling thread, through
// smooth motion, a jump the recovery refines again, and a cut.
TEST(LkTracker, ResultsDoNotDependOnTheThreadCount) {
  TexturedScene scene(9, kPoints), other(10, kPoints);
  const Eigen::Matrix3d hs[5] = {canvas_to_frame(0, 0), canvas_to_frame(3.3, -1.7, 0.01), canvas_to_frame(6.5, -3.2, 0.02),
                                 canvas_to_frame(46, 22, 0.02), canvas_to_frame(46, 22, 0.02)};
  std::vector<image::GrayImage> images(5);
  std::vector<Features> features(5, Features(small_options().capacity));
  for (int t = 0; t < 5; ++t) {
    (t < 4 ? scene : other).render(hs[t], kW, kH, &images[t]);
    (t < 4 ? scene : other).features(hs[t], kW, kH, &features[t]);
  }
  int jump_tracks = 0;
  const auto run = [&](ThreadPool* pool) {
    LkTracker tracker(small_options(), pool);
    TrackFrame out(tracker.capacity());
    std::vector<TrackedPoint> points;
    for (int t = 0; t < 5; ++t) {
      EXPECT_TRUE(tracker.update(features[t], image::view_of(images[t]), &out).is_ok());
      points.insert(points.end(), out.points.begin(), out.points.begin() + out.count);
      if (t == 3) jump_tracks = out.count;
    }
    return points;
  };
  const std::vector<TrackedPoint> alone = run(nullptr);
  EXPECT_GT(jump_tracks, 300);  // the recovery's refinements ran
  for (int threads : {2, 3, 4}) {
    ThreadPool pool(threads);
    const std::vector<TrackedPoint> split = run(&pool);
    ASSERT_EQ(split.size(), alone.size()) << threads << " threads";
    for (size_t k = 0; k < alone.size(); ++k) {
      ASSERT_EQ(split[k].track_id, alone[k].track_id) << threads << " threads, point " << k;
      ASSERT_EQ(std::memcmp(&split[k].x, &alone[k].x, sizeof(float)), 0) << threads << " threads, point " << k;
      ASSERT_EQ(std::memcmp(&split[k].y, &alone[k].y, sizeof(float)), 0) << threads << " threads, point " << k;
    }
  }
}

TEST(LkTracker, BadFramesEndOrRestartTracksCleanly) {
  TexturedScene scene(9, kPoints);
  LkTracker tracker(small_options());
  TrackFrame out(tracker.capacity());
  Features f(tracker.capacity());
  image::GrayImage img, flat;
  const Eigen::Matrix3d h = canvas_to_frame(0, 0);
  scene.render(h, kW, kH, &img);
  scene.features(h, kW, kH, &f);
  RunStats stats;
  ASSERT_TRUE(tracker.update(f, image::view_of(img), &out).is_ok());
  // The same frame again: every track stays where it is.
  ASSERT_TRUE(tracker.update(f, image::view_of(img), &out).is_ok());
  check_frame(out, h, h, kW, kH, &stats);
  EXPECT_GT(out.count, 600);
  EXPECT_LT(stats.worst_error, 0.05);
  // Black, then saturated: nothing can be refined into them (the keypoints stay, as a detector's
  // might on noise), and tracks start again on the next real frame.
  for (uint8_t level : {uint8_t{0}, uint8_t{255}}) {
    flat.width = kW, flat.height = kH;
    flat.pixels.assign(kW * kH, level);
    ASSERT_TRUE(tracker.update(f, image::view_of(flat), &out).is_ok());
    EXPECT_EQ(out.count, 0);
  }
  ASSERT_TRUE(tracker.update(f, image::view_of(img), &out).is_ok());
  EXPECT_EQ(out.count, 0);  // the tracks on the flat frame could not follow into it
  ASSERT_TRUE(tracker.update(f, image::view_of(img), &out).is_ok());
  EXPECT_GT(out.count, 600);
  // A smaller frame ends every track; a larger one than planned is an error.
  image::GrayImage small;
  scene.render(h, 320, 240, &small);
  scene.features(h, 320, 240, &f);
  ASSERT_TRUE(tracker.update(f, image::view_of(small), &out).is_ok());
  EXPECT_EQ(out.count, 0);
  ASSERT_TRUE(tracker.update(f, image::view_of(small), &out).is_ok());
  stats = RunStats();
  check_frame(out, h, h, 320, 240, &stats);
  EXPECT_GT(out.count, 200);
  image::GrayImage big;
  big.width = kW + 1, big.height = kH;
  big.pixels.assign(static_cast<size_t>(kW + 1) * kH, 9);
  EXPECT_FALSE(tracker.update(f, image::view_of(big), &out).is_ok());
}

TEST(LkTracker, PointsLeavingTheViewEnd) {
  TexturedScene scene(11, kPoints);
  LkTracker tracker(small_options());
  TrackFrame out(tracker.capacity());
  Features f(tracker.capacity());
  image::GrayImage img;
  RunStats stats;
  Eigen::Matrix3d prev;
  for (int t = 0; t < 10; ++t) {  // 12 px a frame to the left: a column of points leaves each frame
    const Eigen::Matrix3d h = canvas_to_frame(-12.0 * t, 0);
    scene.render(h, kW, kH, &img);
    scene.features(h, kW, kH, &f);
    ASSERT_TRUE(tracker.update(f, image::view_of(img), &out).is_ok());
    if (t > 0) check_frame(out, prev, h, kW, kH, &stats);  // every point in view, as truth says
    prev = h;
  }
  EXPECT_LT(stats.worst_error, 0.25);
}

TEST(LkTracker, RefusesBadArguments) {
  LkTracker tracker(small_options());
  Features f(tracker.capacity());
  image::GrayImage img;
  img.width = kW, img.height = kH;
  img.pixels.assign(kW * kH, 100);
  TrackFrame small_out(16);
  EXPECT_FALSE(tracker.update(f, image::view_of(img), &small_out).is_ok());
  EXPECT_FALSE(tracker.update(f, image::view_of(img), nullptr).is_ok());
  TrackFrame out(tracker.capacity());
  EXPECT_FALSE(tracker.update(f, image::GrayView{}, &out).is_ok());
  Features too_many(4096);
  too_many.count = 4096;
  EXPECT_FALSE(tracker.update(too_many, image::view_of(img), &out).is_ok());
}

}  // namespace
}  // namespace xfeat
