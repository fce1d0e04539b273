#include "runtime/track/fundamental_solvers.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "runtime/track/point_normalization.h"

namespace xfeat {
namespace {

using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Vector9d = Eigen::Matrix<double, 9, 1>;

// A^T A of the epipolar equations x1^T F x0 = 0 (F row-major in the unknown vector), in
// normalised coordinates. 9x9 whatever the count, so the storage is fixed.
Matrix9d epipolar_normal_matrix(const Eigen::Vector2d* p0, const Eigen::Vector2d* p1, const int* indices,
                                int count, const Eigen::Matrix3d& t0, const Eigen::Matrix3d& t1) {
  Matrix9d ata = Matrix9d::Zero();
  Vector9d r;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector2d q0 = apply_normalization(t0, p0[indices[k]]);
    const Eigen::Vector2d q1 = apply_normalization(t1, p1[indices[k]]);
    const double x = q0.x(), y = q0.y(), u = q1.x(), v = q1.y();
    r << u * x, u * y, u, v * x, v * y, v, x, y, 1.0;
    ata.selfadjointView<Eigen::Lower>().rankUpdate(r);
  }
  return ata;
}

Eigen::Matrix3d as_matrix(const Vector9d& e) {
  Eigen::Matrix3d m;
  m << e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8);
  return m;
}

// Back to pixels (F = T1^T Fn T0), unit Frobenius norm with a fixed sign, so that equal models
// compare equal.
bool finish(const Eigen::Matrix3d& fn, const Eigen::Matrix3d& t0, const Eigen::Matrix3d& t1, Eigen::Matrix3d* f) {
  Eigen::Matrix3d m = t1.transpose() * fn * t0;
  const double norm = m.norm();
  if (!m.allFinite() || !(norm > 0.0)) return false;
  m /= norm;
  int largest = 0;
  for (int k = 1; k < 9; ++k) {
    if (std::abs(m.data()[k]) > std::abs(m.data()[largest])) largest = k;
  }
  if (m.data()[largest] < 0.0) m = -m;
  *f = m;
  return true;
}

// Real roots of c3 x^3 + c2 x^2 + c1 x + c0, at most 3, each polished by Newton steps.
int solve_cubic(double c3, double c2, double c1, double c0, double roots[3]) {
  const double scale = std::max({std::abs(c3), std::abs(c2), std::abs(c1), std::abs(c0)});
  if (!(scale > 0.0)) return 0;
  int n = 0;
  if (std::abs(c3) < 1e-12 * scale) {  // degree dropped: quadratic or linear
    if (std::abs(c2) < 1e-12 * scale) {
      if (std::abs(c1) < 1e-12 * scale) return 0;
      roots[0] = -c0 / c1;
      return 1;
    }
    const double disc = c1 * c1 - 4.0 * c2 * c0;
    if (disc < 0.0) return 0;
    const double q = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
    roots[n++] = q / c2;
    if (q != 0.0) roots[n++] = c0 / q;
    return n;
  }
  // Depressed cubic t^3 + p t + q with x = t - b/3.
  const double b = c2 / c3, c = c1 / c3, d = c0 / c3;
  const double p = c - b * b / 3.0;
  const double q = 2.0 * b * b * b / 27.0 - b * c / 3.0 + d;
  const double disc = q * q / 4.0 + p * p * p / 27.0;
  if (disc > 0.0) {
    const double s = std::sqrt(disc);
    roots[n++] = std::cbrt(-q / 2.0 + s) + std::cbrt(-q / 2.0 - s) - b / 3.0;
  } else if (p == 0.0) {
    roots[n++] = -b / 3.0;
  } else {
    const double r = 2.0 * std::sqrt(-p / 3.0);
    const double phi = std::acos(std::clamp(3.0 * q / (p * r), -1.0, 1.0)) / 3.0;
    const double kTwoThirdsPi = 2.0943951023931957;
    for (int k = 0; k < 3; ++k) roots[n++] = r * std::cos(phi - k * kTwoThirdsPi) - b / 3.0;
  }
  for (int k = 0; k < n; ++k) {
    for (int step = 0; step < 2; ++step) {
      const double x = roots[k];
      const double value = ((c3 * x + c2) * x + c1) * x + c0;
      const double slope = (3.0 * c3 * x + 2.0 * c2) * x + c1;
      if (slope != 0.0) roots[k] = x - value / slope;
    }
  }
  return n;
}

}  // namespace

bool fundamental_8_point(const Eigen::Vector2d* p0, const Eigen::Vector2d* p1, const int* indices, int count,
                         Eigen::Matrix3d* f) {
  if (count < 8) return false;
  const Eigen::Matrix3d t0 = hartley_normalization(p0, indices, count);
  const Eigen::Matrix3d t1 = hartley_normalization(p1, indices, count);
  const Eigen::SelfAdjointEigenSolver<Matrix9d> eig(epipolar_normal_matrix(p0, p1, indices, count, t0, t1));
  if (eig.info() != Eigen::Success) return false;
  // A second (near-)zero eigenvalue: the correspondences do not determine F.
  if (!(eig.eigenvalues()(1) > 1e-12 * eig.eigenvalues()(8))) return false;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(as_matrix(eig.eigenvectors().col(0)),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s(svd.singularValues()(0), svd.singularValues()(1), 0.0);
  return finish(svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose(), t0, t1, f);
}

int fundamental_7_point(const Eigen::Vector2d* p0, const Eigen::Vector2d* p1, const int* sample,
                        Eigen::Matrix3d f[3]) {
  const Eigen::Matrix3d t0 = hartley_normalization(p0, sample, 7);
  const Eigen::Matrix3d t1 = hartley_normalization(p1, sample, 7);
  const Eigen::SelfAdjointEigenSolver<Matrix9d> eig(epipolar_normal_matrix(p0, p1, sample, 7, t0, t1));
  if (eig.info() != Eigen::Success) return 0;
  // The null space of 7 equations is 2-D: a third (near-)zero eigenvalue means a degenerate sample.
  if (!(eig.eigenvalues()(2) > 1e-12 * eig.eigenvalues()(8))) return 0;
  const Eigen::Matrix3d f1 = as_matrix(eig.eigenvectors().col(0));
  const Eigen::Matrix3d f2 = as_matrix(eig.eigenvectors().col(1));

  // det(a F1 + (1 - a) F2) is a cubic in a: its coefficients from values at a = 0, 1, -1, 2.
  auto det_at = [&](double a) { return (a * f1 + (1.0 - a) * f2).determinant(); };
  const double d0 = det_at(0.0), d1 = det_at(1.0), dm = det_at(-1.0), d2 = det_at(2.0);
  const double c0 = d0;
  const double c2 = 0.5 * (d1 + dm) - d0;
  const double odd = 0.5 * (d1 - dm);         // c3 + c1
  const double c3 = (d2 - c0 - 4.0 * c2 - 2.0 * odd) / 6.0;
  const double c1 = odd - c3;
  double roots[3];
  const int n_roots = solve_cubic(c3, c2, c1, c0, roots);
  int n = 0;
  for (int k = 0; k < n_roots; ++k) {
    if (finish(roots[k] * f1 + (1.0 - roots[k]) * f2, t0, t1, &f[n])) ++n;
  }
  return n;
}

}  // namespace xfeat
