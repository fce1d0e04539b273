#include "runtime/star/star_reference_tracker.h"

#include <algorithm>
#include <cstddef>

namespace xfeat {
namespace {

TrackerOptions reference_mode(TrackerOptions options, int capacity) {
  options.mode = TrackingMode::kReferenceFrame;
  options.capacity = capacity;
  return options;
}

}  // namespace

StarReferenceTracker::StarReferenceTracker(const FineMatcherDesc& fine_matcher, int capacity, ThreadPool* pool,
                                           TrackerOptions options)
    : reference_(std::max(capacity, 0)),
      matcher_(fine_matcher, capacity, pool),
      matches_(std::max(capacity, 0)),
      reference_matches_(static_cast<size_t>(std::max(capacity, 0))),
      tracker_(reference_mode(options, capacity)) {}

Status StarReferenceTracker::set_reference(const DenseFeatures& reference) {
  if (reference.count < 0 || reference.count > reference.capacity() || reference.count > reference_.capacity())
    return Status::error("StarReferenceTracker: the reference has %d points, capacity %d", reference.count,
                         reference_.capacity());
  const size_t n = static_cast<size_t>(reference.count);
  std::copy_n(reference.xy.begin(), 2 * n, reference_.xy.begin());
  std::copy_n(reference.inv_scale.begin(), n, reference_.inv_scale.begin());
  std::copy_n(reference.descriptors.begin(), kDescriptorDim * n, reference_.descriptors.begin());
  reference_.count = reference.count;
  if (Status s = tracker_.set_reference_points(reference.count); !s) return s;
  has_reference_ = true;
  return Status::ok();
}

Status StarReferenceTracker::update(const DenseFeatures& current, TrackFrame* out) {
  if (!has_reference_) return Status::error("StarReferenceTracker::update: no reference set");
  // The current frame first: its end of each match is the refined one (see the header).
  if (Status s = matcher_.match(current, reference_, &matches_); !s) return s;
  for (int k = 0; k < matches_.count; ++k) {
    const StarMatch& m = matches_.pairs[k];
    reference_matches_[k] = ReferenceMatch{m.i1, m.x0, m.y0, m.x1, m.y1, m.confidence};
  }
  return tracker_.update_with_matches(reference_matches_.data(), matches_.count, out);
}

}  // namespace xfeat
