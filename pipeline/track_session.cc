#include "xfeat/pipeline.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>

#include <vector>

#include "pipeline/frame_feed.h"
#include "pipeline/source_pixels.h"
#include "pipeline/track_drawing.h"
#include "pipeline/track_pipeline.h"
#include "platform/stream/frame_encoder.h"
#include "platform/capture/monotonic_clock.h"
#include "xfeat/open_sink.h"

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

struct TrackSession::State {
  TrackSessionOptions options;
  std::unique_ptr<TrackPipeline> pipeline;
  FrameFeed feed;
  capture::CapturedFrame frame;
  bool have_frame = false;
  std::unique_ptr<stream::MatchSink> sink;
  std::unique_ptr<TrackFrame> out;
  std::unique_ptr<stream::FrameEncoder> encoder;
  TrackDrawing drawing;
  std::vector<FrameObserver*> observers;
  uint64_t index = 0;
  int64_t start_us = 0;
  bool closed = false;
};

TrackSession::TrackSession() : state_(std::make_unique<State>()) {}

TrackSession::~TrackSession() { close(); }

Status TrackSession::open(const TrackSessionOptions& options) {
  State& st = *state_;
  st.options = options;
  if (st.options.reference_frame >= 0) st.options.tracker.mode = TrackingMode::kReferenceFrame;
  const bool lk = st.options.use_lk && !st.options.star && st.options.reference_frame < 0;
  st.pipeline = st.options.star ? make_star_track_pipeline()
                : lk            ? make_lk_track_pipeline(st.options.extractor, st.options.lk_tracker)
                                : make_sparse_track_pipeline(st.options.extractor, st.options.tracker);
  Status s = st.feed.open(st.options.source, st.pipeline->frame_width(), st.pipeline->frame_height(),
                         st.options.source_options, st.options.source_timeout_ms);
  if (s) s = st.feed.next(&st.frame);
  st.have_frame = static_cast<bool>(s);
  if (s && !st.options.draw_dir.empty()) s = make_dir(st.options.draw_dir);
  if (s) s = stream::open_sink(st.options.sink.c_str(), stream::SinkOptions{}, &st.sink);
  if (!s) {
    st.feed.stop();
    st.closed = true;
    return s;
  }
  st.out = std::make_unique<TrackFrame>(st.pipeline->capacity());
  st.encoder = std::make_unique<stream::FrameEncoder>(
      st.options.format, st.pipeline->capacity(),
      stream::JsonlOptions{st.options.tracker.mode == TrackingMode::kReferenceFrame});
  st.start_us = capture::monotonic_us();
  return s;
}

void TrackSession::add_observer(FrameObserver* observer) { state_->observers.push_back(observer); }

bool TrackSession::done() const {
  const State& st = *state_;
  return st.closed || !st.have_frame || st.frame.end_of_stream || stop_requested_.load(std::memory_order_relaxed) ||
         (st.options.max_frames > 0 && st.index >= st.options.max_frames);
}

Status TrackSession::step() {
  State& st = *state_;
  if (done()) return Status::ok();
  if (st.options.pace_fps > 0 && !st.feed.live()) {
    const int64_t due_us = st.start_us + static_cast<int64_t>(st.index * 1e6 / st.options.pace_fps);
    const int64_t wait_us = due_us - capture::monotonic_us();
    if (wait_us > 0) ::usleep(static_cast<useconds_t>(wait_us));
  }
  const int64_t got_us = capture::monotonic_us();
  const int reference = st.options.reference_frame;
  Status s;
  // Frames before the reference are read, not tracked.
  if (reference < 0 || st.index >= static_cast<uint64_t>(reference)) {
    const bool is_reference = reference >= 0 && st.index == static_cast<uint64_t>(reference);
    s = st.pipeline->track(st.frame.image, is_reference, st.out.get());
    const double track_ms = (capture::monotonic_us() - got_us) / 1000.0;
    if (s && !st.options.draw_dir.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "/frame_%06llu.png", static_cast<unsigned long long>(st.index));
      s = st.drawing.draw_and_write(st.frame.image, *st.out, st.options.draw_dir + name);
    }
    if (s) {
      st.out->frame = st.index;
      st.out->t_capture_us = st.frame.t_capture_us;
      to_source_pixels(st.frame.source, st.out.get());
      // Cameras stamp frames with CLOCK_MONOTONIC, so latency is capture to output; files have no
      // capture clock, so it is read to output.
      const int64_t now_us = capture::monotonic_us();
      st.out->latency_ms = static_cast<float>((now_us - (st.feed.live() ? st.frame.t_capture_us : got_us)) / 1000.0);
      s = st.encoder->encode(*st.out);
    }
    if (s) s = st.sink->write(st.encoder->data(), st.encoder->size());
    if (s) {
      ++summary_.frames;
      summary_.tracked += st.out->count;
      const TrackedFrameView view{st.index,          st.frame.image,        st.frame.source, *st.out,
                                  st.encoder->data(), st.encoder->size(), track_ms};
      for (FrameObserver* o : st.observers) o->on_frame(view);
    }
  }
  st.feed.release(st.frame);
  st.have_frame = false;
  ++st.index;
  const bool stop = stop_requested_.load(std::memory_order_relaxed) ||
                    (st.options.max_frames > 0 && st.index >= st.options.max_frames);
  if (s && !stop) {
    s = st.feed.next(&st.frame);
    if (s && st.frame.end_of_stream && st.options.loop && !st.feed.live()) s = st.feed.rewind(&st.frame);
    st.have_frame = static_cast<bool>(s);
  }
  return s;
}

const char* TrackSession::source_name() const { return state_->feed.describe(); }
const char* TrackSession::sink_name() const { return state_->sink ? state_->sink->uri() : "?"; }
int TrackSession::frame_width() const { return state_->pipeline ? state_->pipeline->frame_width() : 0; }
int TrackSession::frame_height() const { return state_->pipeline ? state_->pipeline->frame_height() : 0; }
int TrackSession::capacity() const { return state_->pipeline ? state_->pipeline->capacity() : 0; }
int TrackSession::last_count() const { return state_->out ? state_->out->count : 0; }

double TrackSession::fps_so_far() const {
  const State& st = *state_;
  const double seconds = (capture::monotonic_us() - st.start_us) / 1e6;
  return summary_.frames / (seconds > 1e-9 ? seconds : 1e-9);
}

Status TrackSession::close() {
  State& st = *state_;
  if (st.closed) return Status::ok();
  st.closed = true;
  summary_.seconds = (capture::monotonic_us() - st.start_us) / 1e6;
  if (st.have_frame) st.feed.release(st.frame);
  st.have_frame = false;
  // Per-client figures first: close() frees the client slots.
  summary_.sink = st.sink->stats();
  const Status closed = st.sink->close();
  st.feed.stop();
  summary_.track_ids = st.pipeline->track_ids();
  summary_.camera_dropped = st.feed.dropped();
  return closed;
}

}  // namespace xfeat
