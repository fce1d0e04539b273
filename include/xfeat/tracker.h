// Keypoint tracks from frame-to-frame matches.
//
// Previous-frame mode: each frame's features are matched (MnnMatcher) to the previous frame's. A
// track id follows a keypoint along its matches, with an age in frames (1 on its first match);
// an unmatched keypoint starts a new track, whose id is drawn from a monotonic 64-bit counter
// (TrackId) when the track is first matched (and so first reported): ids are never reused, and a
// point that is lost and found again gets a new id.
//
// Reference-frame mode, as in the published real-time demo (realtime_demo.py): every frame is
// matched to one reference frame (the first frame, or set_reference()), the homography
// reference -> current is estimated by RANSAC and reported, and the track id is a stable id of
// the reference keypoint; age counts consecutive frames in which it was matched.
//
// Optional geometric verification (previous-frame mode) flags inliers by a RANSAC homography or
// fundamental matrix; reference-frame mode always flags them by its homography. Tracks follow all
// mutual matches; the flag only reports the verification.
//
// Reference-frame mode also takes matches made elsewhere (XFeat*'s semi-dense matcher,
// runtime/star/star_reference_tracker.h): set_reference_points() names a reference of N points
// without descriptors, and update_with_matches() gives each frame's matches to it the same ids,
// ages, inlier flags and homography.
//
// Storage is fixed at construction; update() never allocates.
//
//   Tracker tracker(TrackerOptions{});
//   TrackFrame out(tracker.capacity());
//   for each frame: extract features; Status s = tracker.update(features, &out);
#pragma once

#include <cstddef>  // before include/xfeat/features.h, which uses size_t without it
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "xfeat/features.h"
#include "xfeat/geometry_options.h"
#include "xfeat/matches.h"
#include "xfeat/mnn_matcher.h"
#include "xfeat/status.h"
#include "xfeat/track_frame.h"

namespace xfeat {

enum class TrackingMode {
  kPreviousFrame,   // match each frame to the one before
  kReferenceFrame,  // match each frame to a fixed reference, report the homography to it
};

// A match to the reference frame made outside the tracker, for update_with_matches().
struct ReferenceMatch {
  int32_t reference_point;         // index of the reference frame's point: the track it continues
  float x, y;                      // the matched position in the current frame
  float reference_x, reference_y;  // the reference point's position
  float confidence;                // reported as TrackedPoint::confidence
};

struct TrackerOptions {
  int capacity = kDefaultTopK;  // keypoints per frame
  TrackingMode mode = TrackingMode::kPreviousFrame;
  float min_cossim = MnnMatcher::kNoMinCossim;        // the demo uses 0.82
  GeometryModel verification = GeometryModel::kNone;  // previous-frame mode only
  RansacOptions ransac;
  // Reference-frame mode reports a homography only from more than 10 matches and with at least 50
  // inliers, as the demo does (fewer are mostly wrong matches on a weak frame).
  int min_matches_for_homography = 11;
  int min_inliers_for_homography = 50;
  // The first id handed out. Only tests change it, to start the counter near a limit (2^32).
  TrackId first_track_id = 0;

  // The published real-time demo's settings: reference frame, min_cossim 0.82, RANSAC
  // homography at 4 px, 700 iterations, confidence 0.995.
  static TrackerOptions realtime_demo();
};

class Tracker {
 public:
  static constexpr TrackId kNoTrackId = std::numeric_limits<TrackId>::max();
  static constexpr int32_t kMaxAge = std::numeric_limits<int32_t>::max();  // ages saturate here

  // `pool`: threads the matcher splits its rows over (e.g. the extractor's; it must outlive the
  // tracker); nullptr: the calling thread only. The matches do not depend on it.
  explicit Tracker(const TrackerOptions& options = TrackerOptions(), ThreadPool* pool = nullptr);
  ~Tracker();
  Tracker(Tracker&&) noexcept;
  Tracker& operator=(Tracker&&) noexcept;
  const TrackerOptions& options() const { return options_; }
  int capacity() const { return options_.capacity; }

  // Matches `current` to the previous (or reference) frame and writes, for every keypoint
  // matched, [track_id, x, y, prev_x, prev_y, age, inlier] to out, in ascending index of the
  // previous (reference) keypoint. Sets out->frame (updates since construction, from 0),
  // count, points, has_homography and homography; leaves the caller's t_capture_us and
  // latency_ms alone. The first frame has nothing to match: count 0 (in reference mode it
  // becomes the reference). current.count <= capacity(); out->capacity() >= capacity().
  Status update(const Features& current, TrackFrame* out);

  // Reference-frame mode: matches from now on go to these features; their keypoints get new
  // ids when first matched. An error in previous-frame mode.
  Status set_reference(const Features& reference);

  // Reference-frame mode with matches made elsewhere: the reference is now `points` points
  // (<= capacity()) known only by index; their ids are handed out when first matched. update()
  // with features refuses such a reference (it has no descriptors to match).
  Status set_reference_points(int points);

  // Reference-frame mode: writes the n matches (n <= capacity(), distinct reference points of the
  // current reference) to out as update() does, in their order: [track_id, x, y, prev_x =
  // reference_x, prev_y = reference_y, age, inlier] with the confidence (has_confidence), and the
  // homography reference -> current fitted to them.
  Status update_with_matches(const ReferenceMatch* matches, int n, TrackFrame* out);

  // Forgets the previous (reference) frame: the next update() starts afresh. Ids stay unique.
  void reset() { anchor_count_ = -1; }

  // The id the next new track will get (ids handed out so far: first_track_id ..
  // next_track_id() - 1).
  TrackId next_track_id() const { return next_track_id_; }

 private:
  Status check_features(const Features& f, const char* what) const;
  // Clears out and checks its capacity; then counts the update.
  Status begin_update(TrackFrame* out);
  void store_anchor(const Features& f);
  void clear_anchor_tracks(int points);
  Status verify(int n, TrackFrame* out);
  // The shared end of both updates, for the n matches in matches_ (i0: the anchor's point) whose
  // positions are in geometry_ and out->points: verification, ids and ages (carried by the anchor's
  // points in reference mode, by the current frame's `current_count` points otherwise).
  Status assign_tracks(int n, int current_count, TrackFrame* out);

  TrackerOptions options_;
  MnnMatcher matcher_;
  Matches matches_;
  struct Geometry;  // the RANSAC verifier and the matched positions it fits (private: runtime/track/)
  std::unique_ptr<Geometry> geometry_;
  std::vector<uint8_t> inliers_;          // [capacity]

  // The anchor: the frame matches go to (the previous frame, or the reference). -1 = none yet.
  int anchor_count_ = -1;
  bool anchor_has_descriptors_ = false;    // false after set_reference_points()
  std::vector<float> anchor_xy_;           // [capacity][2]
  std::vector<float> anchor_descriptors_;  // [capacity][64]
  std::vector<TrackId> anchor_ids_;        // [capacity] kNoTrackId until first matched
  std::vector<int32_t> anchor_ages_;       // [capacity] consecutive frames matched, 0 = none
  std::vector<TrackId> next_ids_;          // [capacity] this frame's, swapped into the anchor
  std::vector<int32_t> next_ages_;

  TrackId next_track_id_ = 0;
  uint64_t frame_index_ = 0;
};

}  // namespace xfeat
