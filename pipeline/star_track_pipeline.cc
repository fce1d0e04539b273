// Semi-dense XFeat* tracking for `xfeat track --star`: each frame's dense points (both scales)
// matched to the reference frame's, which are extracted once and kept by the
// StarReferenceTracker, and refined by the fine matcher.
#include "pipeline/track_pipeline.h"
#include "runtime/star/dense_extractor.h"
#include "runtime/star/star_reference_tracker.h"
#include "xfeat_model.h"

namespace xfeat {
namespace {

class StarTrackPipeline : public TrackPipeline {
 public:
  explicit StarTrackPipeline(const StarModelDesc& model)
      : extractor_(model),
        tracker_(*model.fine_matcher, extractor_.capacity(), &extractor_.pool()),
        points_(extractor_.capacity()) {}

  int frame_width() const override { return extractor_.frame_width(); }
  int frame_height() const override { return extractor_.frame_height(); }
  int capacity() const override { return tracker_.capacity(); }
  uint32_t track_ids() const override { return tracker_.next_track_id(); }

  Status track(const image::GrayView& frame, bool is_reference, TrackFrame* out) override {
    Status s = extractor_.extract(frame, &points_);
    if (s && is_reference) s = tracker_.set_reference(points_);
    if (s) s = tracker_.update(points_, out);
    return s;
  }

 private:
  DenseExtractor extractor_;
  StarReferenceTracker tracker_;
  DenseFeatures points_;  // this frame's
};

}  // namespace

std::unique_ptr<TrackPipeline> make_star_track_pipeline() {
  return std::make_unique<StarTrackPipeline>(model::default_star_model());
}

}  // namespace xfeat
