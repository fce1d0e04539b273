// Lucas–Kanade tracking for `xfeat track` (the default, --tracker lk): keypoints of each frame,
// tracks refined into it from the previous frame and confirmed by its keypoints (LkTracker).
#include "pipeline/track_pipeline.h"
#include "runtime/track/lk_tracker.h"
#include "xfeat_model.h"

namespace xfeat {
namespace {

class LkTrackPipeline : public TrackPipeline {
 public:
  LkTrackPipeline(const ExtractorOptions& extractor, const LkTrackerOptions& tracker)
      : extractor_(model::default_graph(), extractor), tracker_(with_frame_size(tracker), &extractor_.pool()),
        features_(tracker.capacity) {}

  int frame_width() const override { return extractor_.frame_width(); }
  int frame_height() const override { return extractor_.frame_height(); }
  int capacity() const override { return tracker_.capacity(); }
  TrackId track_ids() const override { return tracker_.next_track_id(); }

  Status track(const image::GrayView& frame, bool /*is_reference: no reference mode*/, TrackFrame* out) override {
    Status s = extractor_.extract(frame, features_);
    if (s) s = tracker_.update(features_, frame, out);
    return s;
  }

 private:
  // The pyramids are planned for the graph's frame, the one every frame is resized to.
  LkTrackerOptions with_frame_size(LkTrackerOptions o) const {
    o.max_width = extractor_.frame_width();
    o.max_height = extractor_.frame_height();
    return o;
  }

  Extractor extractor_;
  LkTracker tracker_;
  Features features_;
};

}  // namespace

std::unique_ptr<TrackPipeline> make_lk_track_pipeline(const ExtractorOptions& extractor,
                                                      const LkTrackerOptions& tracker) {
  return std::make_unique<LkTrackPipeline>(extractor, tracker);
}

}  // namespace xfeat
