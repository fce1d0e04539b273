#include "pipeline/track_session.h"

#include <sys/stat.h>

#include <cstdio>

#include "pipeline/source_pixels.h"
#include "platform/capture/monotonic_clock.h"
#include "platform/stream/open_sink.h"

namespace xfeat {
namespace {

Status make_dir(const std::string& dir) {
  struct stat st;
  if (::stat(dir.c_str(), &st) == 0)
    return S_ISDIR(st.st_mode) ? Status::ok() : Status::error("--draw %s exists and is not a directory", dir.c_str());
  if (::mkdir(dir.c_str(), 0755) != 0) return Status::error("cannot create --draw directory %s", dir.c_str());
  return Status::ok();
}

}  // namespace

TrackSession::TrackSession() = default;

TrackSession::~TrackSession() { close(); }

Status TrackSession::open(const TrackSessionOptions& options) {
  options_ = options;
  if (options_.reference_frame >= 0) options_.tracker.mode = TrackingMode::kReferenceFrame;
  const bool lk = options_.use_lk && !options_.star && options_.reference_frame < 0;
  pipeline_ = options_.star ? make_star_track_pipeline()
              : lk          ? make_lk_track_pipeline(options_.extractor, options_.lk_tracker)
                            : make_sparse_track_pipeline(options_.extractor, options_.tracker);
  Status s = feed_.open(options_.source, pipeline_->frame_width(), pipeline_->frame_height());
  if (s) s = feed_.next(&frame_);
  have_frame_ = static_cast<bool>(s);
  if (s && !options_.draw_dir.empty()) s = make_dir(options_.draw_dir);
  if (s) s = stream::open_sink(options_.sink.c_str(), stream::SinkOptions{}, &sink_);
  if (!s) {
    feed_.stop();
    closed_ = true;
    return s;
  }
  out_ = std::make_unique<TrackFrame>(pipeline_->capacity());
  encoder_ = std::make_unique<stream::FrameEncoder>(
      options_.format, pipeline_->capacity(),
      stream::JsonlOptions{options_.tracker.mode == TrackingMode::kReferenceFrame});
  start_us_ = capture::monotonic_us();
  return s;
}

void TrackSession::add_observer(FrameObserver* observer) { observers_.push_back(observer); }

bool TrackSession::done() const {
  return closed_ || !have_frame_ || frame_.end_of_stream || stop_requested_.load(std::memory_order_relaxed) ||
         (options_.max_frames > 0 && index_ >= options_.max_frames);
}

Status TrackSession::step() {
  if (done()) return Status::ok();
  const int64_t got_us = capture::monotonic_us();
  const int reference = options_.reference_frame;
  Status s;
  // Frames before the reference are read, not tracked.
  if (reference < 0 || index_ >= static_cast<uint64_t>(reference)) {
    s = pipeline_->track(frame_.image, reference >= 0 && index_ == static_cast<uint64_t>(reference), out_.get());
    const double track_ms = (capture::monotonic_us() - got_us) / 1000.0;
    if (s && !options_.draw_dir.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "/frame_%06llu.png", static_cast<unsigned long long>(index_));
      s = drawing_.draw_and_write(frame_.image, *out_, options_.draw_dir + name);
    }
    if (s) {
      out_->frame = index_;
      out_->t_capture_us = frame_.t_capture_us;
      to_source_pixels(frame_.source, out_.get());
      // Cameras stamp frames with CLOCK_MONOTONIC, so latency is capture to output; files have no
      // capture clock, so it is read to output.
      const int64_t now_us = capture::monotonic_us();
      out_->latency_ms = static_cast<float>((now_us - (feed_.live() ? frame_.t_capture_us : got_us)) / 1000.0);
      s = encoder_->encode(*out_);
    }
    if (s) s = sink_->write(encoder_->data(), encoder_->size());
    if (s) {
      ++summary_.frames;
      summary_.tracked += out_->count;
      const TrackedFrameView view{index_, frame_.image, frame_.source, *out_, encoder_->data(), encoder_->size(),
                                  track_ms};
      for (FrameObserver* o : observers_) o->on_frame(view);
    }
  }
  feed_.release(frame_);
  have_frame_ = false;
  ++index_;
  const bool stop = stop_requested_.load(std::memory_order_relaxed) ||
                    (options_.max_frames > 0 && index_ >= options_.max_frames);
  if (s && !stop) {
    s = feed_.next(&frame_);
    have_frame_ = static_cast<bool>(s);
  }
  return s;
}

double TrackSession::fps_so_far() const {
  const double seconds = (capture::monotonic_us() - start_us_) / 1e6;
  return summary_.frames / (seconds > 1e-9 ? seconds : 1e-9);
}

Status TrackSession::close() {
  if (closed_) return Status::ok();
  closed_ = true;
  summary_.seconds = (capture::monotonic_us() - start_us_) / 1e6;
  if (have_frame_) feed_.release(frame_);
  have_frame_ = false;
  // Per-client figures first: close() frees the client slots.
  summary_.sink = sink_->stats();
  const Status closed = sink_->close();
  feed_.stop();
  summary_.track_ids = pipeline_->track_ids();
  summary_.camera_dropped = feed_.dropped();
  return closed;
}

}  // namespace xfeat
