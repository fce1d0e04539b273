// Options of the Lucas-Kanade tracker (`xfeat track --tracker lk`, the default): how tracks are
// refined, confirmed by keypoints, recovered after fast motion and checked by geometry. The
// tracker itself, and what each step does, is described in runtime/track/lk_tracker.h.
#pragma once

#include "xfeat/features.h"
#include "xfeat/geometry_options.h"

namespace xfeat {

// One pyramidal Lucas-Kanade refinement: window and stopping rule, per pyramid level.
struct LkRefineParams {
  int half_window = 10;     // the window is (2 * half_window + 1)^2 pixels
  int max_iterations = 20;  // per level
  float epsilon = 0.01f;    // stop when a step is shorter than this, in level pixels
};

struct LkTrackerOptions {
  int capacity = kDefaultTopK;  // keypoints per frame, and the most points one frame reports
  int max_tracks = 2048;        // live tracks at once (<= capacity)
  int max_width = 480, max_height = 360;  // the largest frame (the pyramids' storage)

  // Lucas–Kanade.
  // Pyramid levels: 2 halvings reach about 4x the window beyond the motion prediction; each level
  // costs every track one more refinement.
  int levels = 3;
  // A step under 0.1 px ends a level (the first level of a refinement, which starts from the
  // prediction: under 0.025 px). Measured on the dev sets against 0.01 px everywhere: fewer
  // iterations and no less precise (98.0 -> 98.8% within 1 px on the normal set, 91.8 -> 94.2% on
  // the hard one: once the motion prediction is good, further steps mostly follow noise).
  // At most 8 iterations per level: a refinement still moving after 8 is mostly one that ends
  // anyway (a weak or repetitive patch); against 20, the dev sets keep their precision and the
  // TUM frames take 8-20% fewer iterations.
  LkRefineParams lk{/*half_window: 15x15*/ 7, /*max_iterations*/ 8, /*epsilon px*/ 0.1f};
  // The window on the coarser levels (<= lk.half_window): they only have to land within the finest
  // level's reach, and 11x11 costs 45% less than 15x15 (measured no less precise on the dev sets).
  int coarse_half_window = 5;
  float min_eigenvalue = 0.25f;   // (grey level / px)^2 per pixel: weaker templates do not track
  float min_correlation = 0.7f;   // patch correlation (gain/bias invariant) a refined point must
                                  // keep on every level
  float max_fb_error_px = 0.5f;   // forward-backward: the backward refinement must return this close
  int fb_levels = 2;              // pyramid levels of the backward refinement (1: ~60 fewer tracks
                                  // a frame on the hard dev set)
  // Tracks end (and none start) this close to the frame's edge: a window reaching past the edge
  // reads replicated border pixels that do not move with the scene (measured on the dev sets:
  // 99.2% within 1 px inside 10 px of the edge, 82-92% closer).
  float border_px = 10.0f;

  // Association and recovery.
  float match_radius_px = 3.0f;   // a confirming keypoint lies this close to the refined position
  float min_cossim = 0.7f;        // and is this similar in descriptor to the track
  int max_unconfirmed = 6;        // frames in a row a track may live on Lucas–Kanade alone
  float recovery_fraction = 0.5f; // fewer survivors than this fraction: global match and retry
  RansacOptions recovery_ransac = recovery_defaults();

  // Geometry and new tracks.
  GeometryModel verification = GeometryModel::kFundamental8Point;
  RansacOptions ransac = verification_defaults();
  float min_track_distance_px = 5.0f;

  static RansacOptions recovery_defaults();      // homography, 3 px
  static RansacOptions verification_defaults();  // 1 px, 200 iterations
};

}  // namespace xfeat
