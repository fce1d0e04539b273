// What `xfeat track` runs on each frame it tracks: sparse XFeat with Lucas–Kanade tracks
// (Extractor + LkTracker, frame to frame), sparse XFeat matches (Extractor + Tracker, to the
// previous frame or to a reference frame) or semi-dense XFeat* (DenseExtractor +
// StarReferenceTracker, to a reference frame only). The command's loop (source, sink, drawing,
// summary) is the same for both. Storage is reserved when a pipeline is made; track() does not
// allocate.
#pragma once

#include <cstdint>
#include <memory>

#include "xfeat/extractor.h"
#include "xfeat/gray_image.h"
#include "xfeat/status.h"
#include "xfeat/track_frame.h"
#include "xfeat/tracker.h"
#include "runtime/track/lk_tracker.h"

namespace xfeat {

class TrackPipeline {
 public:
  virtual ~TrackPipeline() = default;

  // The frame size track() takes (the generated graphs').
  virtual int frame_width() const = 0;
  virtual int frame_height() const = 0;
  // Most points one frame can report: the TrackFrame and encoder size.
  virtual int capacity() const = 0;

  // Extracts `frame` and tracks it into `out` (frame pixels). `is_reference`: reference-frame
  // mode's reference frame, which becomes the reference first and is then tracked to itself.
  virtual Status track(const image::GrayView& frame, bool is_reference, TrackFrame* out) = 0;

  // Track ids handed out so far (the summary's mean track length).
  virtual TrackId track_ids() const = 0;
};

std::unique_ptr<TrackPipeline> make_sparse_track_pipeline(const ExtractorOptions& extractor,
                                                          const TrackerOptions& tracker);

// Sub-pixel Lucas–Kanade tracks confirmed by XFeat keypoints (`xfeat track --tracker lk`, the
// default); the pyramids are planned for the graph's frame size.
std::unique_ptr<TrackPipeline> make_lk_track_pipeline(const ExtractorOptions& extractor,
                                                      const LkTrackerOptions& tracker);

// XFeat* reference-frame tracking with the real-time demo's homography settings.
std::unique_ptr<TrackPipeline> make_star_track_pipeline();

}  // namespace xfeat
