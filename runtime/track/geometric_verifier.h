// Geometric verification of matches by RANSAC: a homography (planar scene or pure rotation) or a
// fundamental matrix (general 3-D scene), chosen by GeometryModel. Deterministic (seeded
// SplitMix64 sampling), a fixed iteration budget with the usual confidence-based early stop, a
// threshold in pixels, and least-squares refits of each new best model on its inliers
// (LO-RANSAC). Scratch is allocated by the constructor; estimate() never allocates (fixed-size
// Eigen only).
//
//   GeometricVerifier verifier(4096);
//   RansacResult result;
//   verifier.estimate(GeometryModel::kHomography, RansacOptions(), p0, p1, n, &result, inliers);
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "xfeat/status.h"

namespace xfeat {

enum class GeometryModel {
  kNone,               // no verification: every match counts as an inlier
  kHomography,         // x1 ~ H x0; 4-point normalised DLT; reprojection error in image 1
  kFundamental8Point,  // x1^T F x0 = 0; normalised 8-point; Sampson distance
  kFundamental7Point,  // as above, minimal 7-point samples (fewer iterations for equal confidence)
};

struct RansacOptions {
  int max_iterations = 700;   // the budget; the published real-time demo's maxIters
  double confidence = 0.995;  // stop once a better model is this unlikely; >= 1 always runs the budget
  double threshold_px = 4.0;  // inlier if reprojection error (H) or Sampson distance (F) is below it
  uint64_t seed = 0x5eed;     // the same seed draws the same samples: reproducible results
  int refit_rounds = 3;       // least-squares refits of each new best model on its inliers (LO-RANSAC)
};

struct RansacResult {
  bool found = false;                               // a model with >= minimal-sample inliers
  Eigen::Matrix3d model = Eigen::Matrix3d::Zero();  // H (H(2,2) = 1) or F (unit norm), pixels
  int inlier_count = 0;
  int iterations = 0;  // samples drawn
};

// Correspondences needed by one minimal sample of `model` (0 for kNone).
int minimal_sample_size(GeometryModel model);

class GeometricVerifier {
 public:
  // `capacity`: most correspondences of one estimate() call.
  explicit GeometricVerifier(int capacity);
  int capacity() const { return static_cast<int>(indices_.size()); }

  // Fits `model` to p0[i] <-> p1[i], i < n, and sets inliers[i] to 1 or 0 under the final model.
  // Fewer correspondences than a minimal sample, or no non-degenerate sample: result->found is
  // false and every inliers[i] is 0 (still Status::ok()). model must not be kNone.
  Status estimate(GeometryModel model, const RansacOptions& options, const Eigen::Vector2d* p0,
                  const Eigen::Vector2d* p1, int n, RansacResult* result, uint8_t* inliers);

 private:
  std::vector<int> indices_;  // [capacity] inlier indices for the refit
};

}  // namespace xfeat
