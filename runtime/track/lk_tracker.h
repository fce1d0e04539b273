// Tracks carried by sub-pixel Lucas–Kanade refinement and confirmed by XFeat keypoints.
//
// Each live track has a sub-pixel position and the descriptor of the keypoint that last confirmed
// it. Per frame:
//  1. Prediction: the last frame-to-frame motion (an affine fit to the tracks that survived it;
//     the identity at first) moves every track's position.
//  2. Refinement: pyramidal Lucas–Kanade (image_pyramid.h, kernels::f32_lk_*: bilinear sampling,
//     gain/bias-compensated residual) from the previous frame to this one, starting at the
//     prediction; a track ends unless it converges in view with a well-conditioned template
//     (smallest structure-tensor eigenvalue) at least border_px inside the frame, its patch
//     correlates with the previous one on every level and the backward refinement returns within
//     max_fb_error_px of where it started.
//  3. Recovery: when fewer than recovery_fraction of the tracks survive (fast motion, a cut), the
//     tracks' descriptors are matched to this frame's keypoints (MnnMatcher, the global match of
//     the mnn tracker), a RANSAC homography of those matches becomes the prediction and the lost
//     tracks are refined again from it. A cut gives no homography: its tracks end.
//  4. Association (guided matching): a grid over this frame's keypoints gives each refined track
//     the nearest keypoint within match_radius_px whose descriptor has cosine similarity
//     >= min_cossim with the track's; it confirms the track (its descriptor becomes the track's),
//     and the track keeps its refined position, not the keypoint's. A track without one lives on
//     Lucas–Kanade alone (its patch checks above still apply) for at most max_unconfirmed frames
//     in a row, then ends.
//  5. Geometry: RANSAC (`verification`, fundamental matrix by default) over the tracks' previous
//     and new positions; outliers end and are not reported.
//  6. New tracks: keypoints no track claimed (border_px inside the frame), best score first, start tracks while fewer than
//     max_tracks live, none within min_track_distance_px of a live track or of another new one.
// A track is reported from the first frame it is refined into: [id, x, y, prev_x, prev_y, age,
// inlier = true], age 1 on its first report; its id (a monotonic counter, never reused) is drawn
// then. A frame of another size than the previous one ends every track (the next frame starts
// afresh).
//
// Storage (two pyramids, track and keypoint tables, matcher and RANSAC scratch) is planned at
// construction for max_width x max_height frames and `capacity` keypoints; update() never
// allocates. With a pool, the refinements (steps 2 and 3) and the pyramid's gradients are split
// over its threads, each refinement computed alone with its thread's template scratch: results are
// the same at every thread count.
//
//   LkTracker tracker(LkTrackerOptions{}, &extractor.pool());  // or no pool: the calling thread
//   TrackFrame out(tracker.capacity());
//   for each frame: extract features of `grey`; Status s = tracker.update(features, grey, &out);
#pragma once

#include <Eigen/Core>
#include <cstddef>  // before runtime/features.h, which uses size_t without it
#include <cstdint>
#include <limits>
#include <vector>

#include "xfeat/features.h"
#include "xfeat/gray_image.h"
#include "runtime/kernels/lk_refine.h"
#include "xfeat/matches.h"
#include "xfeat/mnn_matcher.h"
#include "xfeat/status.h"
#include "runtime/track/geometric_verifier.h"
#include "runtime/track/image_pyramid.h"
#include "runtime/track/point_grid.h"
#include "xfeat/track_frame.h"
#include "xfeat/lk_tracker_options.h"

namespace xfeat {

class ThreadPool;  // runtime/threads/thread_pool.h

class LkTracker {
 public:
  using TrackId = decltype(TrackedPoint::track_id);
  static constexpr TrackId kNoTrackId = std::numeric_limits<TrackId>::max();

  // `pool`: threads update() splits the refinements over (it must outlive the tracker); nullptr:
  // the calling thread only.
  explicit LkTracker(const LkTrackerOptions& options = LkTrackerOptions(), ThreadPool* pool = nullptr);
  const LkTrackerOptions& options() const { return options_; }
  int capacity() const { return options_.capacity; }

  // Tracks into `frame` (the grey frame `current` was extracted from, at most max_width x
  // max_height, keypoints in its pixels) and writes this frame's tracked points to out, in the
  // order of the tracks' creation. Sets out->frame (updates since construction, from 0), count and
  // points; no homography or confidence. current.count <= capacity(); out->capacity() >= capacity().
  Status update(const Features& current, const image::GrayView& frame, TrackFrame* out);

  // Ends every track: the next update() starts afresh. Ids stay unique.
  void reset();

  // The id the next reported track will get (ids handed out so far: 0 .. next_track_id() - 1).
  TrackId next_track_id() const { return next_track_id_; }
  int live_tracks() const { return track_count_; }

  // Storage reserved by the constructor (pyramids and tables), bytes.
  size_t pyramid_bytes() const { return pyramids_[0].bytes() + pyramids_[1].bytes(); }

 private:
  // Refines point (px, py) of `from` into `to` from the guess (gx, gy), coarse to fine; true when
  // every check of step 2 but the backward one passes. Writes the position. `scratch`: a resampled
  // template's floats (kernels::lk_template_scratch_floats).
  bool refine(const ImagePyramid& from, const ImagePyramid& to, int levels, float px, float py, float gx, float gy,
              float* scratch, float* qx, float* qy) const;
  // Step 2 for track i from its prediction in (new_x_, new_y_), which it replaces on success.
  bool propagate(int i, float* scratch);
  // alive_[i] = propagate(i) for every track with refine_[i] set, split over the pool.
  void propagate_tracks();
  void recover(const Features& current);
  void associate(const Features& current);
  Status verify();
  void fit_motion();
  void start_tracks(const Features& current);
  bool inside(const ImagePyramid& frame, float x, float y) const;

  LkTrackerOptions options_;
  ImagePyramid pyramids_[2];
  int prev_ = 0;  // which pyramid holds the previous frame
  bool has_prev_ = false;
  ThreadPool* pool_;
  int parts_;  // track ranges: the pool's threads
  std::vector<float> scratch_;  // [parts_] resampled templates (kernels::lk_template_scratch_floats)
  // The kernels (runtime/kernels/lk_refine.h): NEON on aarch64, else the generic ones.
  void (*template_)(const kernels::LkPlane&, float, float, int, float*, kernels::LkTemplate*);
  void (*iterate_)(const kernels::LkPlane&, const kernels::LkTemplate&, float, float, const kernels::LkParams&,
                   kernels::LkResult*);

  // Live tracks [max_tracks], in creation order.
  int track_count_ = 0;
  std::vector<float> x_, y_;
  std::vector<float> descriptors_;  // [max_tracks][64]
  std::vector<TrackId> ids_;        // kNoTrackId until first reported
  std::vector<int32_t> ages_;       // frames reported in a row
  std::vector<int32_t> unconfirmed_;
  // This frame's prediction, then refinement, of each track.
  std::vector<float> new_x_, new_y_;
  std::vector<uint8_t> refine_;  // which tracks propagate_tracks() refines
  std::vector<uint8_t> alive_;

  PointGrid keypoint_grid_, track_grid_;
  std::vector<uint8_t> claimed_;       // [capacity] keypoints confirming a track this frame
  std::vector<int32_t> new_owner_;     // [cells] new-track spacing grid, -1 = empty
  int spacing_cols_ = 0, spacing_rows_ = 0;
  float spacing_cell_ = 1;

  MnnMatcher matcher_;
  Matches matches_;
  GeometricVerifier verifier_;
  std::vector<Eigen::Vector2d> p0_, p1_;
  std::vector<int32_t> verified_track_;  // which track each correspondence is
  std::vector<uint8_t> inliers_;
  double motion_[6] = {1, 0, 0, 0, 1, 0};  // last frame-to-frame affine, the next prediction

  TrackId next_track_id_ = 0;
  uint64_t frame_index_ = 0;
};

}  // namespace xfeat
