#include "xfeat/tracker.h"

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "runtime/track/begin_track_frame.h"
#include "runtime/track/geometric_verifier.h"

namespace xfeat {

struct Tracker::Geometry {
  explicit Geometry(int capacity) : verifier(capacity), p0(capacity), p1(capacity) {}
  GeometricVerifier verifier;
  std::vector<Eigen::Vector2d> p0, p1;  // [capacity] matched positions, anchor and current
};

TrackerOptions TrackerOptions::realtime_demo() {
  TrackerOptions o;
  o.mode = TrackingMode::kReferenceFrame;
  o.min_cossim = 0.82f;
  o.verification = GeometryModel::kHomography;
  o.ransac.threshold_px = 4.0;
  o.ransac.max_iterations = 700;
  o.ransac.confidence = 0.995;
  return o;
}

Tracker::Tracker(const TrackerOptions& options, ThreadPool* pool)
    : options_(options),
      matcher_(std::max(options.capacity, 0), pool),
      matches_(std::max(options.capacity, 0)),
      geometry_(std::make_unique<Geometry>(std::max(options.capacity, 0))) {
  options_.capacity = std::max(options_.capacity, 0);
  const size_t cap = static_cast<size_t>(options_.capacity);
  inliers_.resize(cap);
  anchor_xy_.resize(2 * cap);
  anchor_descriptors_.resize(kDescriptorDim * cap);
  anchor_ids_.resize(cap);
  anchor_ages_.resize(cap);
  next_ids_.resize(cap);
  next_ages_.resize(cap);
  next_track_id_ = options_.first_track_id;
}

Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;

Status Tracker::check_features(const Features& f, const char* what) const {
  if (f.count < 0 || f.count > f.capacity() || f.count > options_.capacity) {
    return Status::error("Tracker: %s has %d keypoints, tracker capacity %d", what, f.count, options_.capacity);
  }
  return Status::ok();
}

void Tracker::store_anchor(const Features& f) {
  anchor_count_ = f.count;
  anchor_has_descriptors_ = true;
  std::copy_n(f.xy.begin(), 2 * static_cast<size_t>(f.count), anchor_xy_.begin());
  std::copy_n(f.descriptors.begin(), kDescriptorDim * static_cast<size_t>(f.count), anchor_descriptors_.begin());
}

void Tracker::clear_anchor_tracks(int points) {
  std::fill_n(anchor_ids_.begin(), points, kNoTrackId);
  std::fill_n(anchor_ages_.begin(), points, 0);
}

Status Tracker::set_reference(const Features& reference) {
  if (options_.mode != TrackingMode::kReferenceFrame) {
    return Status::error("Tracker::set_reference: the tracker is in previous-frame mode");
  }
  if (Status s = check_features(reference, "the reference"); !s) return s;
  store_anchor(reference);
  clear_anchor_tracks(reference.count);
  return Status::ok();
}

Status Tracker::set_reference_points(int points) {
  if (options_.mode != TrackingMode::kReferenceFrame) {
    return Status::error("Tracker::set_reference_points: the tracker is in previous-frame mode");
  }
  if (points < 0 || points > options_.capacity) {
    return Status::error("Tracker: the reference has %d points, tracker capacity %d", points, options_.capacity);
  }
  anchor_count_ = points;
  anchor_has_descriptors_ = false;
  clear_anchor_tracks(points);
  return Status::ok();
}

// Fills out->points[k].inlier (and the homography in reference mode) for the n matches in geometry_.
Status Tracker::verify(int n, TrackFrame* out) {
  const bool reference_mode = options_.mode == TrackingMode::kReferenceFrame;
  const GeometryModel model = reference_mode ? GeometryModel::kHomography : options_.verification;
  if (model == GeometryModel::kNone) {
    for (int k = 0; k < n; ++k) out->points[k].inlier = true;
    return Status::ok();
  }
  RansacResult result;
  if (!reference_mode || n >= options_.min_matches_for_homography) {
    if (Status s = geometry_->verifier.estimate(model, options_.ransac, geometry_->p0.data(), geometry_->p1.data(), n, &result, inliers_.data()); !s) {
      return s;
    }
  }
  // A homography the demo would reject verifies nothing: no flags without a reported model.
  bool accepted = result.found;
  if (reference_mode) {
    accepted = accepted && result.inlier_count >= options_.min_inliers_for_homography;
    out->has_homography = accepted;
    if (accepted) {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out->homography[3 * r + c] = result.model(r, c);
    }
  }
  for (int k = 0; k < n; ++k) out->points[k].inlier = accepted && inliers_[k] != 0;
  return Status::ok();
}

Status Tracker::begin_update(TrackFrame* out) {
  return begin_track_frame("Tracker::update", options_.capacity, out);
}

Status Tracker::update(const Features& current, TrackFrame* out) {
  if (Status s = begin_update(out); !s) return s;
  if (Status s = check_features(current, "the frame"); !s) return s;
  if (anchor_count_ >= 0 && !anchor_has_descriptors_) {
    return Status::error("Tracker::update: the reference has no descriptors (set_reference_points): use "
                         "update_with_matches");
  }
  out->frame = frame_index_++;

  if (anchor_count_ < 0) {  // first frame: nothing to match yet
    store_anchor(current);
    clear_anchor_tracks(current.count);
    return Status::ok();
  }

  if (Status s = matcher_.match(anchor_descriptors_.data(), anchor_count_, current.descriptors.data(), current.count,
                                &matches_, options_.min_cossim);
      !s) {
    return s;
  }
  const int n = matches_.count;
  for (int k = 0; k < n; ++k) {
    const Match& m = matches_.pairs[k];
    const float* a = anchor_xy_.data() + 2 * static_cast<size_t>(m.i0);
    const float* c = current.xy.data() + 2 * static_cast<size_t>(m.i1);
    geometry_->p0[k] = Eigen::Vector2d(a[0], a[1]);
    geometry_->p1[k] = Eigen::Vector2d(c[0], c[1]);
    TrackedPoint& p = out->points[k];
    p.x = c[0];
    p.y = c[1];
    p.prev_x = a[0];
    p.prev_y = a[1];
    p.confidence = 0.0f;  // sparse matches have none
  }
  if (Status s = assign_tracks(n, current.count, out); !s) return s;
  if (options_.mode == TrackingMode::kPreviousFrame) store_anchor(current);
  return Status::ok();
}

Status Tracker::update_with_matches(const ReferenceMatch* matches, int n, TrackFrame* out) {
  if (Status s = begin_update(out); !s) return s;
  if (options_.mode != TrackingMode::kReferenceFrame) {
    return Status::error("Tracker::update_with_matches: the tracker is in previous-frame mode");
  }
  if (anchor_count_ < 0) return Status::error("Tracker::update_with_matches: no reference set");
  if (n < 0 || n > options_.capacity || (n > 0 && matches == nullptr)) {
    return Status::error("Tracker::update_with_matches: %d matches, tracker capacity %d", n, options_.capacity);
  }
  // Each reference point continues one track: an index out of range, or twice, is refused before
  // any state changes (next_ages_, rewritten by assign_tracks, marks the points seen).
  std::fill_n(next_ages_.begin(), anchor_count_, 0);
  for (int k = 0; k < n; ++k) {
    const int32_t r = matches[k].reference_point;
    if (r < 0 || r >= anchor_count_ || next_ages_[r] != 0) {
      return Status::error("Tracker::update_with_matches: match %d names reference point %d (of %d) %s", k, r,
                           anchor_count_, r < 0 || r >= anchor_count_ ? "out of range" : "twice");
    }
    next_ages_[r] = 1;
  }
  out->frame = frame_index_++;
  for (int k = 0; k < n; ++k) {
    const ReferenceMatch& m = matches[k];
    matches_.pairs[k] = Match{m.reference_point, k, 0.0f};
    geometry_->p0[k] = Eigen::Vector2d(m.reference_x, m.reference_y);
    geometry_->p1[k] = Eigen::Vector2d(m.x, m.y);
    TrackedPoint& p = out->points[k];
    p.x = m.x;
    p.y = m.y;
    p.prev_x = m.reference_x;
    p.prev_y = m.reference_y;
    p.confidence = m.confidence;
  }
  matches_.count = n;
  out->has_confidence = true;
  return assign_tracks(n, /*current_count: ids stay with the reference*/ 0, out);
}

Status Tracker::assign_tracks(int n, int current_count, TrackFrame* out) {
  // No check of the id space: 64-bit ids do not run out (track_frame.h).
  if (Status s = verify(n, out); !s) return s;

  // Ids and ages. Previous-frame mode: the current keypoints inherit them (next_*), then become
  // the anchor. Reference mode: the reference keypoints keep their ids; unmatched ones lose their age.
  const bool reference_mode = options_.mode == TrackingMode::kReferenceFrame;
  const int targets = reference_mode ? anchor_count_ : current_count;
  std::fill_n(next_ids_.begin(), targets, kNoTrackId);
  std::fill_n(next_ages_.begin(), targets, 0);
  for (int k = 0; k < n; ++k) {
    const Match& m = matches_.pairs[k];
    TrackId id = anchor_ids_[m.i0];
    if (id == kNoTrackId) id = next_track_id_++;
    // Saturates rather than overflows: a reference point seen for 2.3 years at 30 FPS.
    const int32_t age = anchor_ages_[m.i0] + (anchor_ages_[m.i0] < kMaxAge ? 1 : 0);
    const int target = reference_mode ? m.i0 : m.i1;
    next_ids_[target] = id;
    next_ages_[target] = age;
    out->points[k].track_id = id;
    out->points[k].age = age;
  }
  out->count = n;

  if (reference_mode) {
    // Ids handed out stay with their reference keypoint even when it is missed for a while.
    for (int i = 0; i < anchor_count_; ++i) {
      if (next_ids_[i] == kNoTrackId) next_ids_[i] = anchor_ids_[i];
    }
  }
  std::swap(anchor_ids_, next_ids_);
  std::swap(anchor_ages_, next_ages_);
  return Status::ok();
}

}  // namespace xfeat
