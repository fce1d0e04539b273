// RANSAC on synthetic correspondences with known geometry: a homography with 30% outliers, a
// fundamental matrix from a 3-D scene seen by two cameras (8- and 7-point samples), degenerate
// and too-small inputs, and determinism.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "runtime/track/fundamental_solvers.h"
#include "runtime/track/geometric_verifier.h"
#include "runtime/track/homography_dlt.h"
#include "tests/track/synthetic_sequence.h"

namespace xfeat {
namespace {

constexpr int kCapacity = 1024;

struct Correspondences {
  std::vector<Eigen::Vector2d> p0, p1, p1_exact;
  std::vector<uint8_t> truth;  // 1 = inlier by construction
};

// Mean distance of the frame corners mapped by two homographies, the HPatches corner error.
double corner_error(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Vector2d corners[4] = {{0, 0}, {479, 0}, {479, 359}, {0, 359}};
  double sum = 0.0;
  for (const auto& c : corners) sum += (testing::apply_homography(a, c) - testing::apply_homography(b, c)).norm();
  return sum / 4.0;
}

Correspondences homography_data(const Eigen::Matrix3d& h, int n, double outlier_fraction, double noise_px,
                                unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(0, 480), y(0, 360), u(0, 1);
  std::normal_distribution<double> noise(0, noise_px);
  Correspondences c;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p(x(rng), y(rng));
    const Eigen::Vector2d exact = testing::apply_homography(h, p);
    const bool outlier = u(rng) < outlier_fraction;
    c.p0.push_back(p);
    c.p1_exact.push_back(exact);
    Eigen::Vector2d q(exact.x() + noise(rng), exact.y() + noise(rng));
    // An outlier is a random position, redrawn if it happens to land near the true one.
    while (outlier && (q - exact).norm() < 20.0) q = Eigen::Vector2d(x(rng), y(rng));
    c.p1.push_back(q);
    c.truth.push_back(!outlier);
  }
  return c;
}

TEST(GeometricVerifier, RecoversHomographyAmongOutliers) {
  const Eigen::Matrix3d h = testing::make_homography(0.2, 1.1, 15, -10, 2e-4, -1e-4);
  const Correspondences c = homography_data(h, 400, 0.3, 0.3, 42);
  GeometricVerifier verifier(kCapacity);
  RansacResult result;
  std::vector<uint8_t> inliers(c.p0.size());
  ASSERT_TRUE(verifier.estimate(GeometryModel::kHomography, RansacOptions(), c.p0.data(), c.p1.data(),
                                static_cast<int>(c.p0.size()), &result, inliers.data()).is_ok());
  ASSERT_TRUE(result.found);
  EXPECT_LT(corner_error(result.model, h), 0.5) << "estimated H\n" << result.model << "\ntrue H\n" << h;
  EXPECT_NEAR(result.model(2, 2), 1.0, 1e-12);
  int truth_count = 0;
  for (size_t i = 0; i < inliers.size(); ++i) {
    EXPECT_EQ(inliers[i], c.truth[i]) << "correspondence " << i;
    truth_count += c.truth[i];
  }
  EXPECT_EQ(result.inlier_count, truth_count);
  EXPECT_LT(result.iterations, RansacOptions().max_iterations);  // confidence stopped it early
}

TEST(GeometricVerifier, IsDeterministicAndHonoursTheBudget) {
  const Eigen::Matrix3d h = testing::make_homography(-0.1, 0.9, -5, 8, 0, 1e-4);
  const Correspondences c = homography_data(h, 300, 0.5, 0.5, 7);
  const int n = static_cast<int>(c.p0.size());
  GeometricVerifier verifier(kCapacity);
  RansacOptions options;
  options.confidence = 1.0;  // no early stop
  options.max_iterations = 123;
  RansacResult first, second;
  std::vector<uint8_t> a(n), b(n);
  ASSERT_TRUE(verifier.estimate(GeometryModel::kHomography, options, c.p0.data(), c.p1.data(), n, &first, a.data()).is_ok());
  ASSERT_TRUE(verifier.estimate(GeometryModel::kHomography, options, c.p0.data(), c.p1.data(), n, &second, b.data()).is_ok());
  EXPECT_EQ(first.iterations, 123);
  EXPECT_EQ(first.model, second.model);
  EXPECT_EQ(a, b);
  options.seed = 99;  // another seed still finds the model
  ASSERT_TRUE(verifier.estimate(GeometryModel::kHomography, options, c.p0.data(), c.p1.data(), n, &second, b.data()).is_ok());
  EXPECT_LT(corner_error(second.model, h), 1.0);
}

TEST(GeometricVerifier, TooFewOrDegenerateCorrespondencesFindNothing) {
  GeometricVerifier verifier(kCapacity);
  RansacResult result;
  std::vector<Eigen::Vector2d> p0, p1;
  std::vector<uint8_t> inliers(16, 7);
  for (int i = 0; i < 3; ++i) p0.emplace_back(10.0 * i, 5.0 * i * i), p1.emplace_back(10.0 * i + 1, 5.0 * i * i);
  ASSERT_TRUE(verifier.estimate(GeometryModel::kHomography, RansacOptions(), p0.data(), p1.data(), 3, &result, inliers.data()).is_ok());
  EXPECT_FALSE(result.found);
  EXPECT_EQ(inliers[0] + inliers[1] + inliers[2], 0);
  ASSERT_TRUE(verifier.estimate(GeometryModel::kHomography, RansacOptions(), nullptr, nullptr, 0, &result, nullptr).is_ok());
  EXPECT_FALSE(result.found);

  // All on one line: no homography is determined.
  p0.clear(), p1.clear();
  for (int i = 0; i < 16; ++i) p0.emplace_back(20.0 * i, 3.0 * i + 7), p1.emplace_back(18.0 * i + 4, 2.0 * i + 1);
  ASSERT_TRUE(verifier.estimate(GeometryModel::kHomography, RansacOptions(), p0.data(), p1.data(), 16, &result, inliers.data()).is_ok());
  EXPECT_FALSE(result.found);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(inliers[i], 0);

  EXPECT_FALSE(verifier.estimate(GeometryModel::kNone, RansacOptions(), p0.data(), p1.data(), 16, &result, inliers.data()).is_ok());
  EXPECT_FALSE(verifier.estimate(GeometryModel::kHomography, RansacOptions(), p0.data(), p1.data(), kCapacity + 1, &result,
                                 inliers.data()).is_ok());
}

TEST(HomographyDlt, MinimalAndLeastSquaresAreExactOnExactData) {
  const Eigen::Matrix3d h = testing::make_homography(0.5, 1.3, 40, 20, -3e-4, 2e-4);
  const Correspondences c = homography_data(h, 50, 0.0, 0.0, 3);
  const int four[4] = {0, 1, 2, 3};
  Eigen::Matrix3d est;
  ASSERT_TRUE(homography_from_4_points(c.p0.data(), c.p1.data(), four, &est));
  EXPECT_LT(corner_error(est, h), 1e-6);
  std::vector<int> all(50);
  for (int i = 0; i < 50; ++i) all[i] = i;
  ASSERT_TRUE(homography_least_squares(c.p0.data(), c.p1.data(), all.data(), 50, &est));
  EXPECT_LT(corner_error(est, h), 1e-6);
  EXPECT_LT(homography_sq_error(est, c.p0[7], c.p1[7]), 1e-12);
}

// Two cameras looking at a 3-D point cloud: F = K^-T [t]x R K^-1.
struct TwoViewScene {
  Eigen::Matrix3d f;
  Correspondences c;
};

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& t) {
  Eigen::Matrix3d m;
  m << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  return m;
}

TwoViewScene two_view_scene(int n, double outlier_fraction, double noise_px, unsigned seed) {
  Eigen::Matrix3d k;
  k << 400, 0, 240, 0, 400, 180, 0, 0, 1;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.12, Eigen::Vector3d(0.1, 1.0, 0.05).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(-0.6, 0.05, 0.15);
  TwoViewScene s;
  s.f = k.inverse().transpose() * cross_matrix(t) * r * k.inverse();
  s.f /= s.f.norm();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-2.0, 2.0), y(-1.5, 1.5), z(4.0, 9.0), u(0, 1), ix(0, 480), iy(0, 360);
  std::normal_distribution<double> noise(0, noise_px);
  while (static_cast<int>(s.c.p0.size()) < n) {
    const Eigen::Vector3d world(x(rng), y(rng), z(rng));
    const Eigen::Vector3d q0 = k * world, q1 = k * (r * world + t);
    if (q1.z() <= 0) continue;
    const Eigen::Vector2d a = q0.head<2>() / q0.z(), b = q1.head<2>() / q1.z();
    const bool outlier = u(rng) < outlier_fraction;
    s.c.p0.emplace_back(a.x() + noise(rng), a.y() + noise(rng));
    s.c.p1_exact.push_back(b);
    s.c.p1.push_back(outlier ? Eigen::Vector2d(ix(rng), iy(rng)) : Eigen::Vector2d(b.x() + noise(rng), b.y() + noise(rng)));
    s.c.truth.push_back(!outlier);
  }
  return s;
}

class FundamentalRansac : public ::testing::TestWithParam<GeometryModel> {};

TEST_P(FundamentalRansac, RecoversEpipolarGeometryAmongOutliers) {
  const TwoViewScene s = two_view_scene(400, 0.3, 0.25, 5);
  const int n = static_cast<int>(s.c.p0.size());
  GeometricVerifier verifier(kCapacity);
  RansacOptions options;
  options.threshold_px = 1.0;
  options.max_iterations = 2000;
  RansacResult result;
  std::vector<uint8_t> inliers(n);
  ASSERT_TRUE(verifier.estimate(GetParam(), options, s.c.p0.data(), s.c.p1.data(), n, &result, inliers.data()).is_ok());
  ASSERT_TRUE(result.found);
  EXPECT_NEAR(result.model.norm(), 1.0, 1e-9);

  // Flags are compared with those the true F gives at the same threshold: they differ only for
  // points near the threshold, where the estimate's small error decides.
  int truth = 0, recalled = 0, false_positives = 0, disagreements = 0;
  double sq_sum = 0.0;
  for (int i = 0; i < n; ++i) {
    disagreements += inliers[i] != (sampson_sq_distance(s.f, s.c.p0[i], s.c.p1[i]) < options.threshold_px * options.threshold_px);
    if (s.c.truth[i]) {
      ++truth;
      recalled += inliers[i];
      // The estimated F on noise-free positions: how far it is from the true geometry.
      sq_sum += sampson_sq_distance(result.model, s.c.p0[i], s.c.p1_exact[i]);
    } else {
      false_positives += inliers[i];  // random points that happen to lie near their epipolar line
    }
  }
  const double rms = std::sqrt(sq_sum / truth);
  std::cout << "[ ransac   ] " << (GetParam() == GeometryModel::kFundamental7Point ? "7" : "8") << "-point: "
            << result.iterations << " iterations, recall " << recalled << "/" << truth << ", random points flagged "
            << false_positives << ", flags differing from the true F's " << disagreements << ", rms Sampson vs truth "
            << rms << " px\n";
  EXPECT_GE(recalled, truth * 99 / 100);
  EXPECT_LE(disagreements, n / 50);
  EXPECT_LT(false_positives, n / 20);
  EXPECT_LT(rms, 0.3);
}

INSTANTIATE_TEST_SUITE_P(Models, FundamentalRansac,
                         ::testing::Values(GeometryModel::kFundamental8Point, GeometryModel::kFundamental7Point),
                         [](const ::testing::TestParamInfo<GeometryModel>& param_info) {
                           return param_info.param == GeometryModel::kFundamental7Point ? "SevenPoint" : "EightPoint";
                         });

TEST(FundamentalSolvers, ExactOnExactData) {
  const TwoViewScene s = two_view_scene(20, 0.0, 0.0, 9);
  std::vector<int> all(20);
  for (int i = 0; i < 20; ++i) all[i] = i;
  Eigen::Matrix3d f;
  ASSERT_TRUE(fundamental_8_point(s.c.p0.data(), s.c.p1.data(), all.data(), 20, &f));
  EXPECT_LT(std::min((f - s.f).norm(), (f + s.f).norm()), 1e-6);
  Eigen::Matrix3d seven[3];
  const int solutions = fundamental_7_point(s.c.p0.data(), s.c.p1.data(), all.data(), seven);
  ASSERT_GE(solutions, 1);
  double best = HUGE_VAL;
  for (int k = 0; k < solutions; ++k) {
    best = std::min(best, std::min((seven[k] - s.f).norm(), (seven[k] + s.f).norm()));
    EXPECT_LT(std::abs(seven[k].determinant()), 1e-9);  // rank 2
  }
  EXPECT_LT(best, 1e-6);
  EXPECT_LT(sampson_sq_distance(s.f, s.c.p0[12], s.c.p1[12]), 1e-12);
}

}  // namespace
}  // namespace xfeat
