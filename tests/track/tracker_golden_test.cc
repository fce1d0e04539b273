// The tracker on real features: the golden keypoints and descriptors of tum_00 and tum_05 (TUM
// fr2_desk, 0.5 s apart) as a two-frame sequence, checked against the golden MNN matches and,
// with fundamental-matrix verification, against the ground-truth camera poses; and graffiti_1 ->
// graffiti_2 in reference-frame mode against the HPatches ground-truth homography.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "platform/io/npy.h"
#include "runtime/track/fundamental_solvers.h"
#include "xfeat/tracker.h"
#include "tests/support/shared_data.h"
#include "tests/track/synthetic_sequence.h"

namespace xfeat {
namespace {

constexpr int kCapacity = 4096;
constexpr double kFrameW = 480, kFrameH = 360;

::testing::AssertionResult load_features(const std::string& name, Features* f) {
  const std::string root = ::xfeat::testing::shared_root() + "/golden/" + name + "/";
  io::NpyArray xy, desc, scores;
  for (auto [file, array] : {std::pair{"keypoints.npy", &xy}, {"descriptors.npy", &desc}, {"scores.npy", &scores}}) {
    const Status s = io::read_npy(root + file, array);
    if (!s) return ::testing::AssertionFailure() << s.message();
  }
  const int64_t n = scores.size();
  if (n > f->capacity() || xy.size() != 2 * n || desc.size() != kDescriptorDim * n) {
    return ::testing::AssertionFailure() << name << ": unexpected golden shapes";
  }
  f->count = static_cast<int>(n);
  std::copy(xy.f32.begin(), xy.f32.end(), f->xy.begin());
  std::copy(desc.f32.begin(), desc.f32.end(), f->descriptors.begin());
  std::copy(scores.f32.begin(), scores.f32.end(), f->scores.begin());
  return ::testing::AssertionSuccess();
}

using PointPair = std::tuple<float, float, float, float>;  // prev_x, prev_y, x, y

TEST(TrackerGolden, TumPairMatchesTheReference) {
  XFEAT_REQUIRE_SHARED(a_path, "golden/tum_00/descriptors.npy");
  XFEAT_REQUIRE_SHARED(b_path, "golden/tum_05/descriptors.npy");
  XFEAT_REQUIRE_SHARED(matches_path, "golden/tum_00__tum_05/mnn_matches.npy");
  Features f0(kCapacity), f1(kCapacity);
  ASSERT_TRUE(load_features("tum_00", &f0));
  ASSERT_TRUE(load_features("tum_05", &f1));
  io::NpyArray golden;
  ASSERT_TRUE(io::read_npy(matches_path, &golden).is_ok());

  TrackerOptions options;
  options.capacity = kCapacity;
  Tracker tracker(options);
  TrackFrame out(kCapacity);
  ASSERT_TRUE(tracker.update(f0, &out).is_ok());
  ASSERT_TRUE(tracker.update(f1, &out).is_ok());

  std::set<PointPair> expected, got;
  for (int64_t k = 0; k < golden.shape[0]; ++k) {
    const int i = golden.i32[2 * k], j = golden.i32[2 * k + 1];
    expected.emplace(f0.xy[2 * i], f0.xy[2 * i + 1], f1.xy[2 * j], f1.xy[2 * j + 1]);
  }
  std::set<uint32_t> ids;
  for (int k = 0; k < out.count; ++k) {
    const TrackedPoint& p = out.points[k];
    got.emplace(p.prev_x, p.prev_y, p.x, p.y);
    ids.insert(p.track_id);
    EXPECT_EQ(p.age, 1);
  }
  std::cout << "[ golden   ] tum_00 -> tum_05: " << out.count << " tracks, reference " << expected.size() << " MNN matches\n";
  EXPECT_EQ(got, expected);
  EXPECT_EQ(ids.size(), static_cast<size_t>(out.count));
}

// Camera-to-world pose at the ground-truth sample nearest `t` (groundtruth.txt: t tx ty tz qx qy qz qw).
bool tum_pose(const std::string& path, double t, Eigen::Matrix4d* pose) {
  std::ifstream in(path);
  std::string line;
  double best = HUGE_VAL;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double ts, tx, ty, tz, qx, qy, qz, qw;
    if (!(s >> ts >> tx >> ty >> tz >> qx >> qy >> qz >> qw)) continue;
    if (std::abs(ts - t) >= best) continue;
    best = std::abs(ts - t);
    pose->setIdentity();
    pose->topLeftCorner<3, 3>() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    pose->topRightCorner<3, 1>() = Eigen::Vector3d(tx, ty, tz);
  }
  return best < 0.02;
}

TEST(TrackerGolden, TumPairFundamentalInliersAgreeWithGroundTruthPoses) {
  XFEAT_REQUIRE_SHARED(a_path, "golden/tum_00/descriptors.npy");
  XFEAT_REQUIRE_SHARED(b_path, "golden/tum_05/descriptors.npy");
  XFEAT_REQUIRE_SHARED(gt_path, "data/tum_fr2_desk/groundtruth.txt");
  Features f0(kCapacity), f1(kCapacity);
  ASSERT_TRUE(load_features("tum_00", &f0));
  ASSERT_TRUE(load_features("tum_05", &f1));
  // golden/manifest.json: tum_00 and tum_05 are these two frames (640x480 sources).
  Eigen::Matrix4d pose0, pose1;
  ASSERT_TRUE(tum_pose(gt_path, 1311868169.163498, &pose0));
  ASSERT_TRUE(tum_pose(gt_path, 1311868169.663240, &pose1));
  const Eigen::Matrix4d t01 = pose1.inverse() * pose0;
  Eigen::Matrix3d k, tx;
  k << 520.9, 0, 325.1, 0, 521.0, 249.7, 0, 0, 1;  // TUM fr2 intrinsics, as tools/xfeat_eval.py
  const Eigen::Vector3d t = t01.topRightCorner<3, 1>();
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Eigen::Matrix3d f_true = k.inverse().transpose() * tx * t01.topLeftCorner<3, 3>() * k.inverse();
  const double to_source = 640.0 / kFrameW;  // frame pixels -> source pixels (same in y: 480/360)

  for (GeometryModel model : {GeometryModel::kFundamental8Point, GeometryModel::kFundamental7Point}) {
    TrackerOptions options;
    options.capacity = kCapacity;
    options.verification = model;
    options.ransac.threshold_px = 1.0;
    options.ransac.max_iterations = 2000;
    Tracker tracker(options);
    TrackFrame out(kCapacity);
    ASSERT_TRUE(tracker.update(f0, &out).is_ok());
    ASSERT_TRUE(tracker.update(f1, &out).is_ok());
    int inliers = 0, good = 0, good_inliers = 0;
    for (int k2 = 0; k2 < out.count; ++k2) {
      const TrackedPoint& p = out.points[k2];
      const Eigen::Vector2d a(p.prev_x * to_source, p.prev_y * to_source), b(p.x * to_source, p.y * to_source);
      const bool consistent = sampson_sq_distance(f_true, a, b) < 2.0 * 2.0;  // eval's epi_prec@2px
      good += consistent;
      inliers += p.inlier;
      good_inliers += consistent && p.inlier;
    }
    const double precision_all = double(good) / out.count, precision_inliers = double(good_inliers) / inliers;
    std::cout << "[ golden   ] tum_00 -> tum_05, " << (model == GeometryModel::kFundamental7Point ? "7" : "8")
              << "-point F: " << inliers << "/" << out.count << " inliers; epipolar precision @2px: all matches "
              << 100 * precision_all << "%, inliers " << 100 * precision_inliers << "%\n";
    EXPECT_GT(inliers, out.count * 2 / 5);  // ~60% of the matches agree with the poses within 2 px
    EXPECT_GE(precision_inliers, precision_all);
    EXPECT_GT(precision_inliers, 0.9);
  }
}

TEST(TrackerGolden, GraffitiReferenceModeHomographyMatchesGroundTruth) {
  XFEAT_REQUIRE_SHARED(a_path, "golden/graffiti_1/descriptors.npy");
  XFEAT_REQUIRE_SHARED(b_path, "golden/graffiti_2/descriptors.npy");
  XFEAT_REQUIRE_SHARED(h_path, "data/hpatches/v_graffiti/H_1_2");
  Features f0(kCapacity), f1(kCapacity);
  ASSERT_TRUE(load_features("graffiti_1", &f0));
  ASSERT_TRUE(load_features("graffiti_2", &f1));
  Eigen::Matrix3d h_source;
  std::ifstream in(h_path);
  for (int i = 0; i < 9; ++i) ASSERT_TRUE(in >> h_source(i / 3, i % 3));
  // Both graffiti images are 800x640, area-resized to the 480x360 frame.
  const Eigen::Matrix3d s = Eigen::Vector3d(kFrameW / 800.0, kFrameH / 640.0, 1.0).asDiagonal();
  const Eigen::Matrix3d h_true = s * h_source * s.inverse();

  TrackerOptions options = TrackerOptions::realtime_demo();
  options.capacity = kCapacity;
  Tracker tracker(options);
  TrackFrame out(kCapacity);
  ASSERT_TRUE(tracker.set_reference(f0).is_ok());
  ASSERT_TRUE(tracker.update(f1, &out).is_ok());
  ASSERT_TRUE(out.has_homography);
  Eigen::Matrix3d h;
  for (int i = 0; i < 9; ++i) h(i / 3, i % 3) = out.homography[i];
  const Eigen::Vector2d corners[4] = {{0, 0}, {kFrameW - 1, 0}, {kFrameW - 1, kFrameH - 1}, {0, kFrameH - 1}};
  double error = 0.0;
  for (const auto& c : corners) error += (testing::apply_homography(h, c) - testing::apply_homography(h_true, c)).norm();
  error /= 4.0;
  int inliers = 0;
  for (int k = 0; k < out.count; ++k) inliers += out.points[k].inlier;
  std::cout << "[ golden   ] graffiti_1 -> graffiti_2, reference mode (min_cossim 0.82): " << out.count
            << " matches, " << inliers << " inliers, mean corner error " << error << " px\n";
  EXPECT_LT(error, 3.0);  // HPatches MHA@3
}

}  // namespace
}  // namespace xfeat
