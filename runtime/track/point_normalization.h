// Hartley's normalisation for the DLT and 8-point solvers: translate the centroid to the origin
// and scale the mean distance to sqrt(2). Without it the linear systems mix pixel coordinates
// (~500) with ones and squares (~250000) and lose most of their precision.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace xfeat {

// T maps pixels to normalised coordinates for the points p[indices[0..count)].
inline Eigen::Matrix3d hartley_normalization(const Eigen::Vector2d* p, const int* indices, int count) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int k = 0; k < count; ++k) centroid += p[indices[k]];
  centroid /= count;
  double mean_distance = 0.0;
  for (int k = 0; k < count; ++k) mean_distance += (p[indices[k]] - centroid).norm();
  mean_distance /= count;
  // All points equal: nothing to scale; the solvers reject the sample as degenerate.
  const double scale = mean_distance > 0.0 ? std::sqrt(2.0) / mean_distance : 1.0;
  Eigen::Matrix3d t;
  t << scale, 0.0, -scale * centroid.x(),
       0.0, scale, -scale * centroid.y(),
       0.0, 0.0, 1.0;
  return t;
}

inline Eigen::Vector2d apply_normalization(const Eigen::Matrix3d& t, const Eigen::Vector2d& p) {
  return Eigen::Vector2d(t(0, 0) * p.x() + t(0, 2), t(1, 1) * p.y() + t(1, 2));
}

// Inverse of a hartley_normalization() matrix, in closed form.
inline Eigen::Matrix3d invert_normalization(const Eigen::Matrix3d& t) {
  const double s = t(0, 0);
  Eigen::Matrix3d inv;
  inv << 1.0 / s, 0.0, -t(0, 2) / s,
         0.0, 1.0 / s, -t(1, 2) / s,
         0.0, 0.0, 1.0;
  return inv;
}

}  // namespace xfeat
