// update() must not touch the heap: the runtime allocates only at construction. The global
// allocation functions of this test binary are replaced by counting ones
// (tests/support/allocation_counter.h). Every mode and verification model runs several frames,
// with points appearing and disappearing.
#include <gtest/gtest.h>

#include <vector>

#include "runtime/threads/thread_pool.h"
#include "runtime/track/lk_tracker.h"
#include "xfeat/tracker.h"
#include "tests/support/allocation_counter.h"
#include "tests/track/synthetic_sequence.h"
#include "tests/track/textured_scene.h"

namespace xfeat {
namespace {

using xfeat::testing::AllocationCounter;

constexpr int kCapacity = 1024;
constexpr int kFrames = 6;

struct Case {
  TrackingMode mode;
  GeometryModel verification;
};

class TrackerNoAllocation : public ::testing::TestWithParam<Case> {};

TEST_P(TrackerNoAllocation, UpdateDoesNotAllocate) {
  // Frames made beforehand: the generator allocates, the tracker must not.
  testing::SyntheticSequence seq(800, 11);
  std::vector<Features> frames(kFrames, Features(kCapacity));
  std::vector<int> point_of;
  for (int t = 0; t < kFrames; ++t) {
    const Eigen::Matrix3d h = testing::make_homography(0.02 * t, 1.0 + 0.01 * t, 3.0 * t, -2.0 * t, 1e-5 * t, 0.0);
    seq.frame(h, [t](int p) { return (p + t) % 7 != 0; }, 0.01f, &frames[t], &point_of);
  }

  TrackerOptions options;
  options.capacity = kCapacity;
  options.mode = GetParam().mode;
  options.verification = GetParam().verification;
  options.ransac.confidence = 1.0;  // the whole budget: every code path of the loop runs
  options.ransac.max_iterations = 50;
  AllocationCounter::start();
  Tracker tracker(options);
  TrackFrame out(kCapacity);
  AllocationCounter::stop();
  EXPECT_GT(AllocationCounter::count(), 0);  // the counter works

  AllocationCounter::start();
  int matched = 0;
  for (int t = 0; t < kFrames; ++t) {
    ASSERT_TRUE(tracker.update(frames[t], &out).is_ok());
    matched += out.count;
  }
  if (options.mode == TrackingMode::kReferenceFrame) {
    ASSERT_TRUE(tracker.set_reference(frames[2]).is_ok());
  }
  ASSERT_TRUE(tracker.update(frames[4], &out).is_ok());
  tracker.reset();
  ASSERT_TRUE(tracker.update(frames[1], &out).is_ok());
  AllocationCounter::stop();
  const long during = AllocationCounter::count();
  EXPECT_GT(matched, 500 * (kFrames - 1));
  EXPECT_EQ(during, 0) << "update() allocated " << during << " times";
}

INSTANTIATE_TEST_SUITE_P(
    Modes, TrackerNoAllocation,
    ::testing::Values(Case{TrackingMode::kPreviousFrame, GeometryModel::kNone},
                      Case{TrackingMode::kPreviousFrame, GeometryModel::kHomography},
                      Case{TrackingMode::kPreviousFrame, GeometryModel::kFundamental8Point},
                      Case{TrackingMode::kPreviousFrame, GeometryModel::kFundamental7Point},
                      Case{TrackingMode::kReferenceFrame, GeometryModel::kHomography}));

// The Lucas–Kanade tracker through every path: tracks refined and confirmed, a jump that needs the
// global match, a cut, a frame of another size, reset; on the calling thread and split over a pool.
TEST(LkTrackerNoAllocation, UpdateDoesNotAllocate) {
  testing::TexturedScene scene(13, 1200);
  constexpr int kW = 480, kH = 360;
  std::vector<Features> features(kFrames + 2, Features(kCapacity));
  std::vector<image::GrayImage> images(kFrames + 2);
  for (int t = 0; t < kFrames; ++t) {
    const double jump = t == 3 ? 40 : 0;  // frame 3: beyond the prediction's reach
    const Eigen::Matrix3d h = testing::canvas_to_frame(4.0 * t + jump, -2.0 * t, 0.01 * t);
    scene.render(h, kW, kH, &images[t]);
    scene.features(h, kW, kH, &features[t]);
  }
  testing::TexturedScene other(14, 1200);
  other.render(testing::canvas_to_frame(0, 0), kW, kH, &images[kFrames]);
  other.features(testing::canvas_to_frame(0, 0), kW, kH, &features[kFrames]);
  scene.render(testing::canvas_to_frame(0, 0), 320, 240, &images[kFrames + 1]);
  scene.features(testing::canvas_to_frame(0, 0), 320, 240, &features[kFrames + 1]);

  ThreadPool pool(3);
  for (ThreadPool* threads : {static_cast<ThreadPool*>(nullptr), &pool})
  for (GeometryModel model : {GeometryModel::kFundamental8Point, GeometryModel::kHomography, GeometryModel::kNone}) {
    SCOPED_TRACE(threads ? "3 threads" : "no pool");
    LkTrackerOptions options;
    options.capacity = kCapacity;
    options.verification = model;
    AllocationCounter::start();
    LkTracker tracker(options, threads);
    TrackFrame out(kCapacity);
    AllocationCounter::stop();
    EXPECT_GT(AllocationCounter::count(), 0);

    AllocationCounter::start();
    int tracked = 0;
    for (int t = 0; t < kFrames + 2; ++t) {
      ASSERT_TRUE(tracker.update(features[t], image::view_of(images[t]), &out).is_ok());
      tracked += out.count;
    }
    tracker.reset();
    ASSERT_TRUE(tracker.update(features[0], image::view_of(images[0]), &out).is_ok());
    AllocationCounter::stop();
    const long during = AllocationCounter::count();
    EXPECT_GT(tracked, 300 * (kFrames - 1));
    EXPECT_EQ(during, 0) << "update() allocated " << during << " times";
  }
}

}  // namespace
}  // namespace xfeat
