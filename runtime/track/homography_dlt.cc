#include "runtime/track/homography_dlt.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "runtime/track/point_normalization.h"

namespace xfeat {
namespace {

// Twice the triangle area below which three normalised points (mean distance sqrt(2) from their
// centroid) count as collinear: the homography through them is ill-conditioned.
constexpr double kMinTwiceArea = 1e-4;

bool collinear(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, v = c - a;
  return std::abs(u.x() * v.y() - u.y() * v.x()) < kMinTwiceArea;
}

bool any_three_collinear(const Eigen::Vector2d q[4]) {
  return collinear(q[0], q[1], q[2]) || collinear(q[0], q[1], q[3]) || collinear(q[0], q[2], q[3]) ||
         collinear(q[1], q[2], q[3]);
}

// Scales H so that H(2,2) = 1 when possible (the usual convention), else to unit norm.
bool finish(const Eigen::Matrix3d& h_raw, Eigen::Matrix3d* h) {
  if (!h_raw.allFinite()) return false;
  const double norm = h_raw.norm();
  if (!(norm > 0.0)) return false;
  *h = std::abs(h_raw(2, 2)) > 1e-12 * norm ? Eigen::Matrix3d(h_raw / h_raw(2, 2)) : Eigen::Matrix3d(h_raw / norm);
  return true;
}

}  // namespace

bool homography_from_4_points(const Eigen::Vector2d* p0, const Eigen::Vector2d* p1, const int* sample,
                              Eigen::Matrix3d* h) {
  const Eigen::Matrix3d t0 = hartley_normalization(p0, sample, 4);
  const Eigen::Matrix3d t1 = hartley_normalization(p1, sample, 4);
  Eigen::Vector2d q0[4], q1[4];
  for (int k = 0; k < 4; ++k) {
    q0[k] = apply_normalization(t0, p0[sample[k]]);
    q1[k] = apply_normalization(t1, p1[sample[k]]);
  }
  if (any_three_collinear(q0) || any_three_collinear(q1)) return false;

  // The 8 DLT equations with h33 = 1. In normalised coordinates h33 = 0 would put the sample's
  // centroid at infinity in the other image, which no pair of real views does.
  Eigen::Matrix<double, 8, 8> a;
  Eigen::Matrix<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    const double x = q0[k].x(), y = q0[k].y(), u = q1[k].x(), v = q1[k].y();
    a.row(2 * k) << x, y, 1.0, 0.0, 0.0, 0.0, -u * x, -u * y;
    a.row(2 * k + 1) << 0.0, 0.0, 0.0, x, y, 1.0, -v * x, -v * y;
    b(2 * k) = u;
    b(2 * k + 1) = v;
  }
  const Eigen::PartialPivLU<Eigen::Matrix<double, 8, 8>> lu(a);
  if (!(std::abs(lu.determinant()) > 1e-12)) return false;
  const Eigen::Matrix<double, 8, 1> x = lu.solve(b);
  Eigen::Matrix3d hn;
  hn << x(0), x(1), x(2), x(3), x(4), x(5), x(6), x(7), 1.0;
  return finish(invert_normalization(t1) * hn * t0, h);
}

bool homography_least_squares(const Eigen::Vector2d* p0, const Eigen::Vector2d* p1, const int* indices,
                              int count, Eigen::Matrix3d* h) {
  if (count < 4) return false;
  const Eigen::Matrix3d t0 = hartley_normalization(p0, indices, count);
  const Eigen::Matrix3d t1 = hartley_normalization(p1, indices, count);
  // A^T A accumulated row by row: 9x9 whatever the count, so the storage is fixed.
  Eigen::Matrix<double, 9, 9> ata = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 1> r;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector2d q0 = apply_normalization(t0, p0[indices[k]]);
    const Eigen::Vector2d q1 = apply_normalization(t1, p1[indices[k]]);
    const double x = q0.x(), y = q0.y(), u = q1.x(), v = q1.y();
    r << x, y, 1.0, 0.0, 0.0, 0.0, -u * x, -u * y, -u;
    ata.selfadjointView<Eigen::Lower>().rankUpdate(r);
    r << 0.0, 0.0, 0.0, x, y, 1.0, -v * x, -v * y, -v;
    ata.selfadjointView<Eigen::Lower>().rankUpdate(r);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(ata);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, 9, 1> e = eig.eigenvectors().col(0);  // smallest eigenvalue first
  // A second (near-)zero eigenvalue: the points do not determine H (e.g. all collinear).
  if (!(eig.eigenvalues()(1) > 1e-12 * eig.eigenvalues()(8))) return false;
  Eigen::Matrix3d hn;
  hn << e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8);
  return finish(invert_normalization(t1) * hn * t0, h);
}

}  // namespace xfeat
