// Synthetic frame sequences for tracker tests: a set of scene points, each with its own random
// unit descriptor (re-noised slightly every frame, as a real descriptor drifts), seen through a
// known homography per frame. A visibility rule decides which points a frame contains; each
// frame lists its visible points in a shuffled order, so keypoint indices differ from point ids
// and from frame to frame.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "xfeat/features.h"

namespace xfeat::testing {

// A homography with rotation `angle`, scale, translation and a little perspective, about the
// frame centre.
inline Eigen::Matrix3d make_homography(double angle, double scale, double tx, double ty, double px, double py) {
  Eigen::Matrix3d center, back, motion;
  center << 1, 0, -240, 0, 1, -180, 0, 0, 1;
  back << 1, 0, 240, 0, 1, 180, 0, 0, 1;
  motion << scale * std::cos(angle), -scale * std::sin(angle), tx, scale * std::sin(angle), scale * std::cos(angle), ty,
      px, py, 1;
  Eigen::Matrix3d h = back * motion * center;
  return h / h(2, 2);
}

inline Eigen::Vector2d apply_homography(const Eigen::Matrix3d& h, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = h * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return q.head<2>() / q.z();
}

class SyntheticSequence {
 public:
  SyntheticSequence(int points, unsigned seed) : rng_(seed), base_xy_(points), base_desc_(points) {
    std::uniform_real_distribution<double> x(40, 440), y(30, 330);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    for (int p = 0; p < points; ++p) {
      base_xy_[p] = Eigen::Vector2d(x(rng_), y(rng_));
      base_desc_[p].resize(kDescriptorDim);
      for (float& v : base_desc_[p]) v = normal(rng_);
      normalize(base_desc_[p].data());
    }
  }
  int points() const { return static_cast<int>(base_xy_.size()); }

  // Fills `out` with the points visible[p] at H base_xy; point_of[k] = scene point of keypoint k.
  void frame(const Eigen::Matrix3d& h, const std::function<bool(int)>& visible, float descriptor_noise,
             Features* out, std::vector<int>* point_of) {
    point_of->clear();
    for (int p = 0; p < points(); ++p)
      if (visible(p)) point_of->push_back(p);
    std::shuffle(point_of->begin(), point_of->end(), rng_);
    std::normal_distribution<float> noise(0.0f, descriptor_noise);
    out->count = static_cast<int>(point_of->size());
    for (int k = 0; k < out->count; ++k) {
      const int p = (*point_of)[k];
      const Eigen::Vector2d xy = apply_homography(h, base_xy_[p]);
      out->xy[2 * k] = static_cast<float>(xy.x());
      out->xy[2 * k + 1] = static_cast<float>(xy.y());
      out->scores[k] = 1.0f;
      float* d = out->descriptors.data() + static_cast<size_t>(k) * kDescriptorDim;
      for (int i = 0; i < kDescriptorDim; ++i) d[i] = base_desc_[p][i] + noise(rng_);
      normalize(d);
    }
  }

 private:
  static void normalize(float* d) {
    double sq = 0.0;
    for (int i = 0; i < kDescriptorDim; ++i) sq += d[i] * d[i];
    const float inv = static_cast<float>(1.0 / std::sqrt(sq));
    for (int i = 0; i < kDescriptorDim; ++i) d[i] *= inv;
  }

  std::mt19937 rng_;
  std::vector<Eigen::Vector2d> base_xy_;
  std::vector<std::vector<float>> base_desc_;
};

}  // namespace xfeat::testing
