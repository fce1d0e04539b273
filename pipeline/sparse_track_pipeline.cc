// Sparse XFeat tracking for `xfeat track`: keypoints of each frame, mutual nearest neighbours to
// the previous (or reference) frame's, tracks by the Tracker.
#include "pipeline/track_pipeline.h"
#include "xfeat_model.h"

namespace xfeat {
namespace {

class SparseTrackPipeline : public TrackPipeline {
 public:
  SparseTrackPipeline(const ExtractorOptions& extractor, const TrackerOptions& tracker)
      : extractor_(model::default_graph(), extractor),
        tracker_(tracker, &extractor_.pool()),  // the matcher on the extractor's threads
        features_(tracker.capacity) {}

  int frame_width() const override { return extractor_.frame_width(); }
  int frame_height() const override { return extractor_.frame_height(); }
  int capacity() const override { return tracker_.capacity(); }
  TrackId track_ids() const override { return tracker_.next_track_id(); }

  Status track(const image::GrayView& frame, bool is_reference, TrackFrame* out) override {
    Status s = extractor_.extract(frame, features_);
    if (s && is_reference) s = tracker_.set_reference(features_);
    if (s) s = tracker_.update(features_, out);
    return s;
  }

 private:
  Extractor extractor_;
  Tracker tracker_;
  Features features_;
};

}  // namespace

std::unique_ptr<TrackPipeline> make_sparse_track_pipeline(const ExtractorOptions& extractor,
                                                          const TrackerOptions& tracker) {
  return std::make_unique<SparseTrackPipeline>(extractor, tracker);
}

}  // namespace xfeat
