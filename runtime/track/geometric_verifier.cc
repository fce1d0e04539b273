#include "runtime/track/geometric_verifier.h"

#include <algorithm>
#include <cmath>

#include "runtime/track/deterministic_rng.h"
#include "runtime/track/fundamental_solvers.h"
#include "runtime/track/homography_dlt.h"

namespace xfeat {
namespace {

constexpr int kMaxModelsPerSample = 3;  // the 7-point solver's cubic has up to 3 real roots

bool is_fundamental(GeometryModel model) {
  return model == GeometryModel::kFundamental8Point || model == GeometryModel::kFundamental7Point;
}

int solve_minimal(GeometryModel model, const Eigen::Vector2d* p0, const Eigen::Vector2d* p1, const int* sample,
                  Eigen::Matrix3d models[kMaxModelsPerSample]) {
  switch (model) {
    case GeometryModel::kHomography: return homography_from_4_points(p0, p1, sample, &models[0]) ? 1 : 0;
    case GeometryModel::kFundamental8Point: return fundamental_8_point(p0, p1, sample, 8, &models[0]) ? 1 : 0;
    case GeometryModel::kFundamental7Point: return fundamental_7_point(p0, p1, sample, models);
    case GeometryModel::kNone: break;
  }
  return 0;
}

// Both F models refit with the 8-point least squares (the 7-point solver is minimal only).
bool solve_least_squares(GeometryModel model, const Eigen::Vector2d* p0, const Eigen::Vector2d* p1,
                         const int* indices, int count, Eigen::Matrix3d* m) {
  if (model == GeometryModel::kHomography) return homography_least_squares(p0, p1, indices, count, m);
  return fundamental_8_point(p0, p1, indices, count, m);
}

// The error test is chosen once per model, outside the loop over correspondences.
int count_inliers(GeometryModel model, const Eigen::Matrix3d& m, const Eigen::Vector2d* p0,
                  const Eigen::Vector2d* p1, int n, double sq_threshold, uint8_t* inliers) {
  int count = 0;
  if (is_fundamental(model)) {
    for (int i = 0; i < n; ++i) {
      const bool in = sampson_sq_distance(m, p0[i], p1[i]) < sq_threshold;
      count += in;
      if (inliers) inliers[i] = in;
    }
  } else {
    for (int i = 0; i < n; ++i) {
      const bool in = homography_sq_error(m, p0[i], p1[i]) < sq_threshold;
      count += in;
      if (inliers) inliers[i] = in;
    }
  }
  return count;
}

// Samples needed to draw one all-inlier sample with probability `confidence` at this inlier ratio.
double iterations_for_confidence(double confidence, double inlier_ratio, int sample_size) {
  const double all_inliers = std::pow(inlier_ratio, sample_size);
  if (all_inliers >= 1.0) return 1.0;
  if (all_inliers <= 0.0) return HUGE_VAL;
  return std::ceil(std::log(1.0 - confidence) / std::log(1.0 - all_inliers));
}

void draw_sample(DeterministicRng* rng, int n, int size, int* sample) {
  for (int k = 0; k < size; ++k) {
    bool repeated;
    do {
      sample[k] = rng->below(n);
      repeated = std::find(sample, sample + k, sample[k]) != sample + k;
    } while (repeated);
  }
}

// Local optimisation (LO-RANSAC): each new best minimal model is refit by least squares on its
// inliers while that gains inliers. A minimal fit is exact on a few noisy points; the refit
// averages the noise of all of them, which matters most for the 8-point F on real data.
void refine(GeometryModel model, int rounds, const Eigen::Vector2d* p0, const Eigen::Vector2d* p1, int n,
            double sq_threshold, uint8_t* mask, int* indices, Eigen::Matrix3d* best_model, int* best_count) {
  for (int round = 0; round < rounds; ++round) {
    count_inliers(model, *best_model, p0, p1, n, sq_threshold, mask);
    int count = 0;
    for (int i = 0; i < n; ++i) {
      if (mask[i]) indices[count++] = i;
    }
    Eigen::Matrix3d refit;
    if (!solve_least_squares(model, p0, p1, indices, count, &refit)) return;
    const int refit_count = count_inliers(model, refit, p0, p1, n, sq_threshold, nullptr);
    if (refit_count < *best_count) return;
    const bool gained = refit_count > *best_count;
    *best_model = refit;  // equal count: keep the least-squares model, it is the more precise
    *best_count = refit_count;
    if (!gained) return;
  }
}

}  // namespace

int minimal_sample_size(GeometryModel model) {
  switch (model) {
    case GeometryModel::kHomography: return 4;
    case GeometryModel::kFundamental8Point: return 8;
    case GeometryModel::kFundamental7Point: return 7;
    case GeometryModel::kNone: break;
  }
  return 0;
}

GeometricVerifier::GeometricVerifier(int capacity) : indices_(std::max(capacity, 0)) {}

Status GeometricVerifier::estimate(GeometryModel model, const RansacOptions& options, const Eigen::Vector2d* p0,
                                   const Eigen::Vector2d* p1, int n, RansacResult* result, uint8_t* inliers) {
  if (result == nullptr) return Status::error("GeometricVerifier::estimate: no result");
  *result = RansacResult();
  if (model == GeometryModel::kNone) return Status::error("GeometricVerifier::estimate: no model chosen");
  if (n < 0 || n > capacity()) {
    return Status::error("GeometricVerifier::estimate: %d correspondences, capacity %d", n, capacity());
  }
  if (n > 0 && (p0 == nullptr || p1 == nullptr || inliers == nullptr)) {
    return Status::error("GeometricVerifier::estimate: null points or inlier mask");
  }
  if (!(options.threshold_px > 0.0) || options.max_iterations < 1) {
    return Status::error("GeometricVerifier::estimate: threshold %g px, %d iterations", options.threshold_px,
                         options.max_iterations);
  }
  std::fill_n(inliers, n, uint8_t{0});
  const int sample_size = minimal_sample_size(model);
  if (n < sample_size) return Status::ok();

  const double sq_threshold = options.threshold_px * options.threshold_px;
  DeterministicRng rng(options.seed);
  int sample[8];
  Eigen::Matrix3d candidates[kMaxModelsPerSample];
  Eigen::Matrix3d best_model = Eigen::Matrix3d::Zero();
  int best_count = 0;
  double iteration_limit = options.max_iterations;
  int iterations = 0;
  while (iterations < iteration_limit) {
    ++iterations;
    draw_sample(&rng, n, sample_size, sample);
    const int solutions = solve_minimal(model, p0, p1, sample, candidates);
    for (int s = 0; s < solutions; ++s) {
      int count = count_inliers(model, candidates[s], p0, p1, n, sq_threshold, nullptr);
      if (count <= best_count) continue;
      best_count = count;
      best_model = candidates[s];
      refine(model, options.refit_rounds, p0, p1, n, sq_threshold, inliers, indices_.data(), &best_model,
             &best_count);
      count = best_count;
      if (options.confidence < 1.0) {
        iteration_limit = std::min<double>(
            options.max_iterations,
            iterations_for_confidence(options.confidence, static_cast<double>(count) / n, sample_size));
      }
    }
  }
  result->iterations = iterations;
  if (best_count < sample_size) return Status::ok();  // only degenerate samples

  result->found = true;
  result->model = best_model;
  result->inlier_count = count_inliers(model, best_model, p0, p1, n, sq_threshold, inliers);
  return Status::ok();
}

}  // namespace xfeat
