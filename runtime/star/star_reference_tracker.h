// XFeat* in reference-frame mode (`xfeat track --star --reference-frame N`): every frame's
// semi-dense points are matched to one reference frame's by the StarMatcher, and the matches
// become tracks through the Tracker's reference-frame bookkeeping, as in sparse reference mode: a
// track id per reference point, ages, the RANSAC homography reference -> current and the inlier
// flags it gives, plus each match's refinement confidence.
//
// The current frame is the first, refined side of each match: the fine matcher moves the first
// frame's end by its predicted offset, so the reference's end stays its point's coarse position,
// and a track id always names one reference position (prev_x, prev_y) while x, y is refined.
// set_reference() copies the reference's dense points once; every update() matches against that
// copy (the reference is never extracted again) and never allocates.
//
//   DenseExtractor extractor(model);
//   StarReferenceTracker tracker(*model.fine_matcher, extractor.capacity(), &extractor.pool());
//   DenseFeatures points(extractor.capacity());
//   TrackFrame out(tracker.capacity());
//   extractor.extract(reference_frame, &points); tracker.set_reference(points);
//   per frame: extractor.extract(frame, &points); tracker.update(points, &out);
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/dense_graph_desc.h"
#include "runtime/star/dense_features.h"
#include "runtime/star/star_matcher.h"
#include "runtime/star/star_matches.h"
#include "xfeat/status.h"
#include "runtime/threads/thread_pool.h"
#include "xfeat/track_frame.h"
#include "xfeat/tracker.h"

namespace xfeat {

class StarReferenceTracker {
 public:
  // `capacity`: dense points per frame (DenseExtractor::capacity()); `pool` as StarMatcher's.
  // `options`: the homography fit and its acceptance (the real-time demo's by default); mode and
  // capacity are set here.
  StarReferenceTracker(const FineMatcherDesc& fine_matcher, int capacity, ThreadPool* pool = nullptr,
                       TrackerOptions options = TrackerOptions::realtime_demo());
  int capacity() const { return tracker_.capacity(); }

  // The reference from now on; its points get new track ids when first matched.
  Status set_reference(const DenseFeatures& reference);

  // Matches `current` to the reference and writes one record per confident match, in ascending
  // index of the current frame's point; out->capacity() >= capacity(). An error before
  // set_reference().
  Status update(const DenseFeatures& current, TrackFrame* out);

  uint32_t next_track_id() const { return tracker_.next_track_id(); }
  // Mutual nearest neighbours of the last update(), before the confidence filter.
  int coarse_matches() const { return matcher_.coarse_matches(); }

 private:
  DenseFeatures reference_;
  bool has_reference_ = false;
  StarMatcher matcher_;
  StarMatches matches_;
  std::vector<ReferenceMatch> reference_matches_;  // [capacity] matches_ as the Tracker takes them
  Tracker tracker_;
};

}  // namespace xfeat
