// What every tracker's update does first, so that an error leaves an empty frame behind: `out`
// loses its points, homography and confidence flag, and must hold `capacity` points. `who` names
// the caller in the error ("Tracker::update: output holds ...").
#pragma once

#include <algorithm>

#include "xfeat/status.h"
#include "xfeat/track_frame.h"

namespace xfeat {

inline Status begin_track_frame(const char* who, int capacity, TrackFrame* out) {
  if (out == nullptr) return Status::error("%s: no output", who);
  out->count = 0;
  out->has_homography = false;
  out->has_confidence = false;
  std::fill(out->homography, out->homography + 9, 0.0);
  if (out->capacity() < capacity) {
    return Status::error("%s: output holds %d points, tracker capacity %d", who, out->capacity(), capacity);
  }
  return Status::ok();
}

}  // namespace xfeat
