// How the tracker verifies matches geometrically: the model RANSAC fits and its settings
// (TrackerOptions::verification and ::ransac; the verifier itself is runtime/track/geometric_verifier.h).
#pragma once

#include <cstdint>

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

}  // namespace xfeat
