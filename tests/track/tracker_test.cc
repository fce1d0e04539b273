// Tracker invariants on synthetic sequences (tests/track/synthetic_sequence.h): ids unique in a
// frame, persistent along a point, age +1 per frame, a lost-then-found point gets a new id, ids
// never reused; inlier flags under homography verification; reference-frame mode with its
// homography and stable per-reference-keypoint ids, from its own matches and from matches made
// elsewhere (update_with_matches, as XFeat* tracking uses it); argument errors.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "xfeat/tracker.h"
#include "tests/track/synthetic_sequence.h"

namespace xfeat {
namespace {

constexpr int kCapacity = 512;
constexpr int kPoints = 300;
constexpr float kDescriptorNoise = 0.01f;

Eigen::Matrix3d motion(int t) {
  return testing::make_homography(0.01 * t, 1.0 + 0.004 * t, 2.0 * t, -1.5 * t, 2e-6 * t, -1e-6 * t);
}

// Which scene point a reported position is: positions are unique floats, copied exactly.
using PositionIndex = std::map<std::pair<float, float>, int>;
PositionIndex index_positions(const Features& f, const std::vector<int>& point_of) {
  PositionIndex index;
  for (int k = 0; k < f.count; ++k) index[{f.xy[2 * k], f.xy[2 * k + 1]}] = point_of[k];
  return index;
}

double corner_error(const double* h_row_major, const Eigen::Matrix3d& truth) {
  Eigen::Matrix3d h;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) h(r, c) = h_row_major[3 * r + c];
  const Eigen::Vector2d corners[4] = {{0, 0}, {479, 0}, {479, 359}, {0, 359}};
  double sum = 0.0;
  for (const auto& p : corners) sum += (testing::apply_homography(h, p) - testing::apply_homography(truth, p)).norm();
  return sum / 4.0;
}

// Points 0..199 always visible; 200..239 lost in frames 4-6; 240..269 appear at frame 5;
// 270..289 leave at frame 8; 290..299 missing in frame 6 only.
bool visible(int p, int t) {
  if (p < 200) return true;
  if (p < 240) return t < 4 || t >= 7;
  if (p < 270) return t >= 5;
  if (p < 290) return t < 8;
  return t != 6;
}

TEST(Tracker, TrackIdsFollowPointsAndAreNeverReused) {
  TrackerOptions options;
  options.capacity = kCapacity;
  Tracker tracker(options);
  TrackFrame out(kCapacity);
  Features f(kCapacity);
  std::vector<int> point_of;
  testing::SyntheticSequence seq(kPoints, 1);

  struct LastReport {
    int frame = -10;
    uint32_t id = 0;
    int age = 0;
  };
  std::map<int, LastReport> last;  // scene point -> its latest report
  std::map<uint32_t, int> owner;   // track id -> scene point
  std::map<int, std::set<uint32_t>> ids_of_point;
  PositionIndex previous;
  uint32_t highest_id_seen = 0;
  bool any_id_seen = false;

  for (int t = 0; t < 12; ++t) {
    seq.frame(motion(t), [t](int p) { return visible(p, t); }, kDescriptorNoise, &f, &point_of);
    ASSERT_TRUE(tracker.update(f, &out).is_ok()) << "frame " << t;
    EXPECT_EQ(out.frame, static_cast<uint64_t>(t));
    EXPECT_FALSE(out.has_homography);
    const PositionIndex current = index_positions(f, point_of);
    if (t == 0) {
      EXPECT_EQ(out.count, 0);  // nothing to match yet
      previous = current;
      continue;
    }
    int both = 0;
    for (int p = 0; p < kPoints; ++p) both += visible(p, t) && visible(p, t - 1);
    EXPECT_EQ(out.count, both) << "frame " << t << ": every point seen twice in a row is matched";

    std::set<uint32_t> ids_this_frame;
    uint32_t highest_before = highest_id_seen;
    for (int k = 0; k < out.count; ++k) {
      const TrackedPoint& tp = out.points[k];
      const int p = current.at({tp.x, tp.y});
      ASSERT_EQ(previous.at({tp.prev_x, tp.prev_y}), p) << "frame " << t << ": wrong match";
      EXPECT_TRUE(tp.inlier);  // verification off
      EXPECT_TRUE(ids_this_frame.insert(tp.track_id).second) << "id " << tp.track_id << " twice in frame " << t;
      const LastReport& before = last[p];
      if (before.frame == t - 1) {
        EXPECT_EQ(tp.track_id, before.id) << "point " << p << " changed id at frame " << t;
        EXPECT_EQ(tp.age, before.age + 1) << "point " << p << " at frame " << t;
      } else {
        EXPECT_EQ(tp.age, 1) << "point " << p << " at frame " << t;
        EXPECT_EQ(owner.count(tp.track_id), 0u) << "id " << tp.track_id << " reused at frame " << t;
        if (any_id_seen) {
          EXPECT_GT(tp.track_id, highest_before) << "new ids increase";
        }
      }
      const auto [it, inserted] = owner.emplace(tp.track_id, p);
      EXPECT_EQ(it->second, p) << "id " << tp.track_id << " on two points";
      (void)inserted;
      ids_of_point[p].insert(tp.track_id);
      last[p] = LastReport{t, tp.track_id, tp.age};
      highest_id_seen = any_id_seen ? std::max(highest_id_seen, tp.track_id) : tp.track_id;
      any_id_seen = true;
    }
    previous = current;
  }
  // Points lost and found again carry two ids; those always visible one, at age 11.
  for (int p = 200; p < 240; ++p) EXPECT_EQ(ids_of_point[p].size(), 2u) << "point " << p;
  for (int p = 290; p < 300; ++p) EXPECT_EQ(ids_of_point[p].size(), 2u) << "point " << p;
  for (int p = 0; p < 200; ++p) {
    EXPECT_EQ(ids_of_point[p].size(), 1u);
    EXPECT_EQ(last[p].age, 11);
  }
  EXPECT_EQ(tracker.next_track_id(), owner.size());  // ids only for reported tracks
}

TEST(Tracker, HomographyVerificationFlagsDisplacedMatches) {
  TrackerOptions options;
  options.capacity = kCapacity;
  options.verification = GeometryModel::kHomography;
  options.ransac.threshold_px = 3.0;
  Tracker tracker(options);
  TrackFrame out(kCapacity);
  Features f(kCapacity);
  std::vector<int> point_of;
  testing::SyntheticSequence seq(kPoints, 2);
  for (int t = 0; t < 6; ++t) {
    seq.frame(motion(t), [](int) { return true; }, kDescriptorNoise, &f, &point_of);
    // In frame 3, points 0..29 are matched to the wrong place (25 px off): outliers in the
    // matches 2->3 and 3->4.
    if (t == 3) {
      for (int k = 0; k < f.count; ++k)
        if (point_of[k] < 30) f.xy[2 * k] += 25.0f;
    }
    const PositionIndex current = index_positions(f, point_of);
    ASSERT_TRUE(tracker.update(f, &out).is_ok());
    if (t == 0) continue;
    ASSERT_EQ(out.count, kPoints);
    int outliers = 0;
    for (int k = 0; k < out.count; ++k) {
      const TrackedPoint& tp = out.points[k];
      const bool displaced = (t == 3 || t == 4) && current.at({tp.x, tp.y}) < 30;
      EXPECT_EQ(tp.inlier, !displaced) << "frame " << t << " point " << current.at({tp.x, tp.y});
      outliers += !tp.inlier;
    }
    EXPECT_EQ(outliers, (t == 3 || t == 4) ? 30 : 0);
  }
}

TEST(Tracker, VerificationWithTooFewMatchesFlagsNothing) {
  TrackerOptions options;
  options.capacity = kCapacity;
  options.verification = GeometryModel::kFundamental8Point;
  Tracker tracker(options);
  TrackFrame out(kCapacity);
  Features f(kCapacity);
  std::vector<int> point_of;
  testing::SyntheticSequence seq(5, 3);
  for (int t = 0; t < 3; ++t) {
    seq.frame(motion(t), [](int) { return true; }, kDescriptorNoise, &f, &point_of);
    ASSERT_TRUE(tracker.update(f, &out).is_ok());
  }
  ASSERT_EQ(out.count, 5);
  for (int k = 0; k < out.count; ++k) EXPECT_FALSE(out.points[k].inlier);  // 5 < 8: unverified
}

TrackerOptions demo_options() {
  TrackerOptions options = TrackerOptions::realtime_demo();
  options.capacity = kCapacity;
  return options;
}

// Reference-frame mode with the real-time demo's settings; `reference` is the synthetic scene
// seen through the identity, all points visible.
class ReferenceMode : public ::testing::Test {
 protected:
  void SetUp() override {
    seq.frame(Eigen::Matrix3d::Identity(), [](int) { return true; }, kDescriptorNoise, &reference, &reference_points);
  }

  Tracker tracker{demo_options()};
  TrackFrame out{kCapacity};
  Features reference{kCapacity}, f{kCapacity};
  std::vector<int> reference_points, point_of;
  testing::SyntheticSequence seq{kPoints, 4};
};

TEST_F(ReferenceMode, ReportsHomographyAndStableIds) {
  const PositionIndex reference_index = index_positions(reference, reference_points);
  ASSERT_TRUE(tracker.update(reference, &out).is_ok());  // the first frame becomes the reference
  EXPECT_EQ(out.count, 0);
  EXPECT_FALSE(out.has_homography);

  std::map<int, uint32_t> id_of;  // reference point -> id
  std::map<int, int> age_of;
  // Points 200..249 are hidden in frames 2 and 3: same id when they come back, age from 1.
  auto seen = [](int p, int t) { return p < 200 || p >= 250 || t < 2 || t > 3; };
  for (int t = 1; t < 7; ++t) {
    const Eigen::Matrix3d h = testing::make_homography(0.05 * t, 1.0 - 0.02 * t, 6.0 * t, 3.0 * t, 1e-5 * t, 2e-5 * t);
    seq.frame(h, [&](int p) { return seen(p, t); }, kDescriptorNoise, &f, &point_of);
    const PositionIndex current = index_positions(f, point_of);
    ASSERT_TRUE(tracker.update(f, &out).is_ok());
    ASSERT_TRUE(out.has_homography) << "frame " << t;
    EXPECT_LT(corner_error(out.homography, h), 0.05) << "frame " << t;
    int expected = 0;
    for (int p = 0; p < kPoints; ++p) expected += seen(p, t);
    ASSERT_EQ(out.count, expected);
    std::set<uint32_t> ids;
    for (int k = 0; k < out.count; ++k) {
      const TrackedPoint& tp = out.points[k];
      const int p = current.at({tp.x, tp.y});
      ASSERT_EQ(reference_index.at({tp.prev_x, tp.prev_y}), p) << "prev_xy is the reference keypoint";
      EXPECT_TRUE(tp.inlier);
      EXPECT_TRUE(ids.insert(tp.track_id).second);
      if (id_of.count(p)) {
        EXPECT_EQ(tp.track_id, id_of[p]) << "point " << p << " frame " << t;
      }
      id_of[p] = tp.track_id;
      const bool back_after_gap = p >= 200 && p < 250 && t == 4;
      EXPECT_EQ(tp.age, back_after_gap ? 1 : age_of[p] + 1) << "point " << p << " frame " << t;
      age_of[p] = tp.age;
    }
  }
  EXPECT_EQ(id_of.size(), static_cast<size_t>(kPoints));

  // Too few matches for the demo's rules: no homography, no inliers.
  for (int visible_count : {8, 30}) {  // 8 <= 10 matches; 30 matches but < 50 inliers
    seq.frame(motion(1), [&](int p) { return p < visible_count; }, kDescriptorNoise, &f, &point_of);
    ASSERT_TRUE(tracker.update(f, &out).is_ok());
    EXPECT_EQ(out.count, visible_count);
    EXPECT_FALSE(out.has_homography);
    for (int k = 0; k < out.count; ++k) EXPECT_FALSE(out.points[k].inlier);
    for (double v : out.homography) EXPECT_EQ(v, 0.0);
  }

  // A new reference: new ids, above all earlier ones, and the homography is relative to it.
  uint32_t highest = 0;
  for (const auto& [p, id] : id_of) highest = std::max(highest, id);
  const Eigen::Matrix3d h1 = motion(3);
  seq.frame(h1, [](int) { return true; }, kDescriptorNoise, &reference, &reference_points);
  ASSERT_TRUE(tracker.set_reference(reference).is_ok());
  const Eigen::Matrix3d h2 = motion(5);
  seq.frame(h2, [](int) { return true; }, kDescriptorNoise, &f, &point_of);
  ASSERT_TRUE(tracker.update(f, &out).is_ok());
  ASSERT_TRUE(out.has_homography);
  EXPECT_LT(corner_error(out.homography, h2 * h1.inverse()), 0.05);
  ASSERT_EQ(out.count, kPoints);
  for (int k = 0; k < out.count; ++k) {
    EXPECT_GT(out.points[k].track_id, highest);
    EXPECT_EQ(out.points[k].age, 1);
  }
}

// Matches made elsewhere, from the synthetic frame `f` to `reference`: each visible point to its
// reference keypoint, confidence 0.5 + k / 1000 for the k-th.
std::vector<ReferenceMatch> matches_to_reference(const Features& reference, const std::vector<int>& reference_points,
                                                 const Features& f, const std::vector<int>& point_of) {
  std::map<int, int> reference_index;  // scene point -> reference keypoint
  for (size_t r = 0; r < reference_points.size(); ++r) reference_index[reference_points[r]] = static_cast<int>(r);
  std::vector<ReferenceMatch> matches;
  for (int k = 0; k < f.count; ++k) {
    const int r = reference_index.at(point_of[k]);
    matches.push_back({r, f.xy[2 * k], f.xy[2 * k + 1], reference.xy[2 * r], reference.xy[2 * r + 1], 0.5f + k / 1000.0f});
  }
  return matches;
}

TEST_F(ReferenceMode, MatchesMadeElsewhereGetReferenceIdsAgesAndHomography) {
  ASSERT_TRUE(tracker.set_reference_points(reference.count).is_ok());
  EXPECT_FALSE(tracker.update(reference, &out).is_ok()) << "a reference without descriptors cannot match features";

  std::map<int, uint32_t> id_of;  // reference keypoint -> id
  for (int t = 1; t < 4; ++t) {
    const Eigen::Matrix3d h = motion(t);
    // Points 250.. are hidden in frame 2: same id when they come back, age from 1.
    seq.frame(h, [t](int p) { return p < 250 || t != 2; }, kDescriptorNoise, &f, &point_of);
    const std::vector<ReferenceMatch> matches = matches_to_reference(reference, reference_points, f, point_of);
    ASSERT_TRUE(tracker.update_with_matches(matches.data(), static_cast<int>(matches.size()), &out).is_ok());
    ASSERT_TRUE(out.has_homography) << "frame " << t;
    EXPECT_LT(corner_error(out.homography, h), 0.05) << "frame " << t;
    EXPECT_TRUE(out.has_confidence);
    ASSERT_EQ(out.count, static_cast<int>(matches.size()));
    std::set<uint32_t> ids;
    for (int k = 0; k < out.count; ++k) {
      const TrackedPoint& p = out.points[k];
      const ReferenceMatch& m = matches[k];  // in the matches' order
      EXPECT_EQ(p.x, m.x);
      EXPECT_EQ(p.prev_x, m.reference_x);
      EXPECT_EQ(p.prev_y, m.reference_y);
      EXPECT_EQ(p.confidence, m.confidence);
      EXPECT_TRUE(p.inlier);
      EXPECT_TRUE(ids.insert(p.track_id).second);
      const bool back_after_gap = point_of[k] >= 250 && t == 3;
      EXPECT_EQ(p.age, back_after_gap ? 1 : t) << "frame " << t;
      if (id_of.count(m.reference_point)) {
        EXPECT_EQ(p.track_id, id_of[m.reference_point]);
      }
      id_of[m.reference_point] = p.track_id;
    }
  }
  EXPECT_EQ(id_of.size(), static_cast<size_t>(kPoints));
  EXPECT_EQ(tracker.next_track_id(), static_cast<uint32_t>(kPoints));

  // Refused, with no state changed: a point out of range, a point twice, too many matches.
  seq.frame(motion(1), [](int) { return true; }, kDescriptorNoise, &f, &point_of);
  std::vector<ReferenceMatch> bad = matches_to_reference(reference, reference_points, f, point_of);
  bad[3].reference_point = kPoints;
  EXPECT_FALSE(tracker.update_with_matches(bad.data(), static_cast<int>(bad.size()), &out).is_ok());
  bad[3].reference_point = bad[4].reference_point;
  EXPECT_FALSE(tracker.update_with_matches(bad.data(), static_cast<int>(bad.size()), &out).is_ok());
  EXPECT_FALSE(tracker.update_with_matches(bad.data(), kCapacity + 1, &out).is_ok());
  EXPECT_FALSE(tracker.set_reference_points(kCapacity + 1).is_ok());
  EXPECT_EQ(tracker.next_track_id(), static_cast<uint32_t>(kPoints));
}

TEST(Tracker, MatchesMadeElsewhereNeedAReferenceFrame) {
  TrackerOptions options;
  options.capacity = 16;
  Tracker previous_mode(options);
  TrackFrame out(16);
  const ReferenceMatch m{0, 1, 2, 3, 4, 0.5f};
  EXPECT_FALSE(previous_mode.set_reference_points(4).is_ok());
  EXPECT_FALSE(previous_mode.update_with_matches(&m, 1, &out).is_ok());
  options.mode = TrackingMode::kReferenceFrame;
  Tracker reference_mode(options);
  EXPECT_FALSE(reference_mode.update_with_matches(&m, 1, &out).is_ok()) << "no reference yet";
  ASSERT_TRUE(reference_mode.set_reference_points(4).is_ok());
  EXPECT_TRUE(reference_mode.update_with_matches(&m, 1, &out).is_ok());
  EXPECT_EQ(out.count, 1);
}

TEST(Tracker, ResetForgetsThePreviousFrameButNotTheIds) {
  TrackerOptions options;
  options.capacity = kCapacity;
  Tracker tracker(options);
  TrackFrame out(kCapacity);
  Features f(kCapacity);
  std::vector<int> point_of;
  testing::SyntheticSequence seq(50, 5);
  for (int t = 0; t < 2; ++t) {
    seq.frame(motion(t), [](int) { return true; }, kDescriptorNoise, &f, &point_of);
    ASSERT_TRUE(tracker.update(f, &out).is_ok());
  }
  ASSERT_EQ(out.count, 50);
  const uint32_t next = tracker.next_track_id();
  EXPECT_EQ(next, 50u);
  tracker.reset();
  ASSERT_TRUE(tracker.update(f, &out).is_ok());
  EXPECT_EQ(out.count, 0);
  seq.frame(motion(2), [](int) { return true; }, kDescriptorNoise, &f, &point_of);
  ASSERT_TRUE(tracker.update(f, &out).is_ok());
  ASSERT_EQ(out.count, 50);
  for (int k = 0; k < out.count; ++k) {
    EXPECT_GE(out.points[k].track_id, next);
    EXPECT_EQ(out.points[k].age, 1);
  }
}

TEST(Tracker, RejectsBadArguments) {
  TrackerOptions options;
  options.capacity = 16;
  Tracker tracker(options);
  Features big(32), ok(16);
  big.count = 17;
  TrackFrame out(16), small(8);
  EXPECT_FALSE(tracker.update(big, &out).is_ok());
  EXPECT_FALSE(tracker.update(ok, &small).is_ok());
  EXPECT_FALSE(tracker.update(ok, nullptr).is_ok());
  EXPECT_FALSE(tracker.set_reference(ok).is_ok());  // previous-frame mode
  EXPECT_TRUE(tracker.update(ok, &out).is_ok());
}

}  // namespace
}  // namespace xfeat
