// Homography solvers for RANSAC (x1 ~ H x0, pixels): the normalised 4-point DLT for minimal
// samples and the normalised least-squares DLT for the refit on all inliers. Fixed-size Eigen
// only: nothing allocates.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace xfeat {

// From exactly the 4 correspondences p0/p1[sample[0..4)]. False for a degenerate sample (three
// points collinear in either image) or a singular system. H is scaled so that H(2,2) = 1.
bool homography_from_4_points(const Eigen::Vector2d* p0, const Eigen::Vector2d* p1, const int* sample,
                              Eigen::Matrix3d* h);

// Algebraic least squares over p0/p1[indices[0..count)], count >= 4: the eigenvector of the
// smallest eigenvalue of A^T A. False when degenerate or non-finite.
bool homography_least_squares(const Eigen::Vector2d* p0, const Eigen::Vector2d* p1, const int* indices,
                              int count, Eigen::Matrix3d* h);

// Squared reprojection error |H p0 - p1|^2 in pixels^2 (infinite when p0 maps to infinity).
inline double homography_sq_error(const Eigen::Matrix3d& h, const Eigen::Vector2d& p0, const Eigen::Vector2d& p1) {
  const double w = h(2, 0) * p0.x() + h(2, 1) * p0.y() + h(2, 2);
  if (!(w != 0.0)) return HUGE_VAL;
  const double dx = (h(0, 0) * p0.x() + h(0, 1) * p0.y() + h(0, 2)) / w - p1.x();
  const double dy = (h(1, 0) * p0.x() + h(1, 1) * p0.y() + h(1, 2)) / w - p1.y();
  return dx * dx + dy * dy;
}

}  // namespace xfeat
