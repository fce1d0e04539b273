// StarReferenceTracker with a stand-in MLP that always predicts the cell position (6, 4), an
// offset of about (+2, 0) px: the current frame's end of each match is the refined one, the reference's
// end is its point's position, so a track id keeps one prev_x, prev_y; ids, ages, confidences and
// the homography come through the Tracker's reference-frame mode; and its errors.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <vector>

#include "runtime/star/star_reference_tracker.h"
#include "tests/star/stand_in_fine_matcher.h"

namespace xfeat {
namespace {

constexpr int kPoints = 150;
constexpr int kOffsetCell = 4 * 8 + 6;  // y = 4, x = 6: offset (+2, 0) from the cell centre
constexpr float kPeakLogit = 4.0f;      // softmax(3 * 4) over 64: the peak has probability 0.99961

void offset_mlp(int rows, const float*, float*, float*, float* out, ThreadPool&) {
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < 64; ++k) out[r * 64 + k] = k == kOffsetCell ? kPeakLogit : 0.0f;
}


// The expected refinement of offset_mlp along x (sum p * (x - 4), the peak at x = 6) or y
// (sum p * (y - 4), the peak at y = 4: not quite 0).
double expected_offset(bool along_x) {
  const double peak = std::exp(3.0 * kPeakLogit), sum = peak + 63.0;
  double d = 0.0;
  for (int k = 0; k < 64; ++k) d += (k == kOffsetCell ? peak : 1.0) / sum * ((along_x ? k % 8 : k / 8) - 4);
  return d;
}

// Scene points with unit random descriptors, seen shifted by (tx, ty), in `order`.
class Scene {
 public:
  Scene() : xy_(kPoints), desc_(kPoints) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> x(20, 460), y(20, 340);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    for (int p = 0; p < kPoints; ++p) {
      xy_[p] = {x(rng), y(rng)};
      desc_[p].resize(kDescriptorDim);
      double sq = 0;
      for (float& v : desc_[p]) {
        v = normal(rng);
        sq += v * v;
      }
      for (float& v : desc_[p]) v = static_cast<float>(v / std::sqrt(sq));
    }
  }
  DenseFeatures frame(float tx, float ty, const std::vector<int>& order) const {
    DenseFeatures f(kPoints);
    f.count = static_cast<int>(order.size());
    for (int k = 0; k < f.count; ++k) {
      const int p = order[k];
      f.xy[2 * k] = xy_[p].first + tx;
      f.xy[2 * k + 1] = xy_[p].second + ty;
      f.inv_scale[k] = 1.0f;
      std::copy(desc_[p].begin(), desc_[p].end(), f.descriptors.begin() + static_cast<size_t>(k) * kDescriptorDim);
    }
    return f;
  }

 private:
  std::vector<std::pair<float, float>> xy_;
  std::vector<std::vector<float>> desc_;
};

TEST(StarReferenceTracker, RefinesTheCurrentEndAndKeepsTheReferencePoints) {
  const FineMatcherDesc mlp = testing::stand_in_fine_matcher(offset_mlp);
  StarReferenceTracker tracker(mlp, kPoints);
  TrackFrame out(tracker.capacity());
  const Scene scene;
  std::vector<int> all(kPoints);
  std::iota(all.begin(), all.end(), 0);
  const DenseFeatures reference = scene.frame(0, 0, all);
  EXPECT_FALSE(tracker.update(reference, &out).is_ok()) << "no reference yet";
  ASSERT_TRUE(tracker.set_reference(reference).is_ok());

  // The reference against itself, then a shifted frame with 20 points missing, in another order.
  std::vector<int> visible(all.begin() + 20, all.end());
  std::shuffle(visible.begin(), visible.end(), std::mt19937(9));
  const float kShiftX = 5.0f, kShiftY = -3.0f;
  const DenseFeatures shifted = scene.frame(kShiftX, kShiftY, visible);
  const double dx = expected_offset(true), dy = expected_offset(false);
  std::map<TrackId, std::pair<float, float>> prev_of;  // id -> its reference position
  for (int t = 0; t < 2; ++t) {
    const DenseFeatures& current = t == 0 ? reference : shifted;
    SCOPED_TRACE(t == 0 ? "the reference itself" : "shifted frame");
    ASSERT_TRUE(tracker.update(current, &out).is_ok());
    ASSERT_EQ(out.count, current.count);
    EXPECT_TRUE(out.has_confidence);
    ASSERT_TRUE(out.has_homography);
    // Reference -> current is the shift plus the refinement offset, a translation.
    EXPECT_NEAR(out.homography[2], (t ? kShiftX : 0) + dx, 1e-3);
    EXPECT_NEAR(out.homography[5], (t ? kShiftY : 0) + dy, 1e-3);
    for (int k = 0; k < out.count; ++k) {
      const TrackedPoint& p = out.points[k];
      // In ascending index of the current frame's points, each refined by (dx, dy).
      EXPECT_NEAR(p.x, current.xy[2 * k] + dx, 1e-4) << k;
      EXPECT_NEAR(p.y, current.xy[2 * k + 1] + dy, 1e-4) << k;
      EXPECT_NEAR(p.x - p.prev_x, (t ? kShiftX : 0) + dx, 1e-3) << "prev is the reference point, unrefined";
      EXPECT_NEAR(p.confidence, std::exp(3.0 * kPeakLogit) / (std::exp(3.0 * kPeakLogit) + 63.0), 1e-5);
      EXPECT_TRUE(p.inlier);
      EXPECT_EQ(p.age, t + 1);
      const auto [it, first] = prev_of.emplace(p.track_id, std::make_pair(p.prev_x, p.prev_y));
      EXPECT_EQ(first, t == 0) << "ids are handed out on the first frame and kept";
      EXPECT_EQ(it->second, std::make_pair(p.prev_x, p.prev_y)) << "a track keeps its reference point";
    }
  }
  EXPECT_EQ(tracker.next_track_id(), static_cast<TrackId>(kPoints));
  EXPECT_EQ(tracker.coarse_matches(), kPoints - 20);
}

TEST(StarReferenceTracker, RefusesAReferenceAboveItsCapacity) {
  const FineMatcherDesc mlp = testing::stand_in_fine_matcher(offset_mlp);
  StarReferenceTracker tracker(mlp, 8);
  DenseFeatures big(16);
  big.count = 9;
  EXPECT_FALSE(tracker.set_reference(big).is_ok());
}

}  // namespace
}  // namespace xfeat
