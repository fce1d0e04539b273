// Fundamental-matrix solvers for RANSAC (x1^T F x0 = 0, pixels): Hartley's normalised 8-point
// algorithm (minimal samples and the least-squares refit on all inliers) and the 7-point
// algorithm. Fixed-size Eigen only: nothing allocates.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace xfeat {

// Least squares over p0/p1[indices[0..count)], count >= 8, rank 2 enforced by zeroing the
// smallest singular value. F has unit Frobenius norm. False when degenerate or non-finite.
bool fundamental_8_point(const Eigen::Vector2d* p0, const Eigen::Vector2d* p1, const int* indices, int count,
                         Eigen::Matrix3d* f);

// From exactly 7 correspondences p0/p1[sample[0..7)]: the 1, 2 or 3 rank-2 matrices in the 2-D
// null space of the 7 epipolar equations. Writes them to f[0..) and returns how many (0 when
// degenerate). Each has unit Frobenius norm.
int fundamental_7_point(const Eigen::Vector2d* p0, const Eigen::Vector2d* p1, const int* sample,
                        Eigen::Matrix3d f[3]);

// Squared Sampson distance in pixels^2, as tools/xfeat_eval.py computes it:
// (x1^T F x0)^2 / ((F x0)_1^2 + (F x0)_2^2 + (F^T x1)_1^2 + (F^T x1)_2^2).
inline double sampson_sq_distance(const Eigen::Matrix3d& f, const Eigen::Vector2d& p0, const Eigen::Vector2d& p1) {
  const Eigen::Vector3d x0(p0.x(), p0.y(), 1.0), x1(p1.x(), p1.y(), 1.0);
  const Eigen::Vector3d fx0 = f * x0;
  const Eigen::Vector3d ftx1 = f.transpose() * x1;
  const double e = x1.dot(fx0);
  const double d = fx0.x() * fx0.x() + fx0.y() * fx0.y() + ftx1.x() * ftx1.x() + ftx1.y() * ftx1.y();
  return d > 0.0 ? e * e / d : HUGE_VAL;
}

}  // namespace xfeat
