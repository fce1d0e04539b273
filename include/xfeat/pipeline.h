// Camera (or file) to tracks to a stream, as a loop a program runs: what `xfeat track` does.
//
//   xfeat::TrackSession session;
//   xfeat::TrackSessionOptions options;
//   options.source = "v4l2:/dev/video0";
//   options.sink = "tcp://0.0.0.0:9000";
//   xfeat::Status s = session.open(options);   // reserves all memory, reads the first frame
//   while (s && !session.done()) s = session.step();
//   const xfeat::Status closed = session.close();
//
// open() reads the first frame before any output exists, so a source that fails at once leaves no
// stream file or drawing directory behind. step() tracks one frame and performs no heap allocation
// (without --draw). request_stop() may be called from another thread or a signal handler: the
// loop ends on a frame boundary, and close() flushes the sink.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "xfeat/extractor.h"
#include "xfeat/frame_fit.h"
#include "xfeat/gray_image.h"
#include "xfeat/lk_tracker_options.h"
#include "xfeat/match_sink.h"
#include "xfeat/open_frame_source.h"
#include "xfeat/status.h"
#include "xfeat/stream_format.h"
#include "xfeat/track_frame.h"
#include "xfeat/tracker.h"

namespace xfeat {

struct TrackSessionOptions {
  std::string source;                 // frame source URI (images:DIR, raw:..., v4l2:..., libcamera)
  capture::SourceOptions source_options;  // fit, camera buffers, image limits (--max-image-pixels)
  std::string sink = "-";             // -, a file, or tcp://HOST:PORT
  stream::StreamFormat format = stream::StreamFormat::kJsonl;
  std::string draw_dir;               // a PNG per frame with track trails, when not empty
  ExtractorOptions extractor;
  TrackerOptions tracker;             // the mnn tracker's (use_lk false, or a reference frame)
  // Frame-to-frame tracking by Lucas–Kanade tracks confirmed by keypoints (LkTracker, the default,
  // as `xfeat track`'s) rather than by mutual nearest-neighbour matches (Tracker, `--tracker mnn`);
  // reference-frame modes always match.
  bool use_lk = true;
  LkTrackerOptions lk_tracker;
  int reference_frame = -1;           // >= 0: match every frame to this one
  bool star = false;                  // XFeat* semi-dense matches to the reference frame
  uint64_t max_frames = 0;            // 0: until the source ends
  int source_timeout_ms = capture::kDefaultSourceTimeoutMs;  // no frame for this long: the source stalled
  // File sources (a looping, paced demo or test): start over at the end, and read at most
  // pace_fps frames per second (0: as fast as tracking goes). Cameras keep their own rate.
  bool loop = false;
  double pace_fps = 0;
};

// What a tracked frame looks like to an observer, valid during the call only.
struct TrackedFrameView {
  uint64_t index;                         // frame number in the source
  const image::GrayView& image;           // the grey frame the extractor saw (frame pixels)
  const capture::SourceGeometry& source;  // frame pixels -> source pixels
  const TrackFrame& tracks;               // in source pixels, as streamed
  const uint8_t* record;                  // the encoded stream record
  size_t record_size;
  double track_ms;                        // extraction and tracking of this frame
};

// Sees every tracked frame after it was sent to the sink, on the tracking thread: must be quick
// and must not block (hand work to another thread).
class FrameObserver {
 public:
  virtual ~FrameObserver() = default;
  virtual void on_frame(const TrackedFrameView& frame) = 0;
};

struct TrackSummary {
  uint64_t frames = 0;         // frames tracked
  uint64_t tracked = 0;        // sum over frames of tracked points
  double seconds = 0;          // from open() to the last frame
  uint64_t track_ids = 0;      // track ids handed out
  uint64_t camera_dropped = 0; // camera frames dropped because tracking was busy
  stream::SinkStats sink;      // frames sent and lost, per client
  double fps() const { return frames / (seconds > 1e-9 ? seconds : 1e-9); }
  double tracks_per_frame() const { return frames ? double(tracked) / frames : 0.0; }
  double mean_track_length() const { return track_ids ? double(tracked) / track_ids : 0.0; }
};

class TrackSession {
 public:
  TrackSession();
  ~TrackSession();
  TrackSession(const TrackSession&) = delete;
  TrackSession& operator=(const TrackSession&) = delete;

  Status open(const TrackSessionOptions& options);
  // Observers are called in the order added; add them after open(), before the first step().
  void add_observer(FrameObserver* observer);
  // Tracks the current frame, sends it, then reads the next one.
  Status step();
  // True at the end of the source, after max_frames, or once a stop was requested.
  bool done() const;
  // Ends the loop at the next frame boundary; async-signal-safe. A wait for the source's next
  // frame ends too when capture::interrupt_waits() is also called (pipeline/stop_signals.h does).
  void request_stop() { stop_requested_.store(true, std::memory_order_relaxed); }
  bool stop_requested() const { return stop_requested_.load(std::memory_order_relaxed); }
  // Stops the source and closes the sink (flushing what it holds); fills summary().
  Status close();

  const TrackSummary& summary() const { return summary_; }
  const char* source_name() const;
  const char* sink_name() const;
  int frame_width() const;
  int frame_height() const;
  int capacity() const;  // most points in one frame
  // Tracks in the last frame, and frames per second so far (progress lines).
  int last_count() const;
  double fps_so_far() const;

 private:
  struct State;  // source, pipeline, sink, encoder and drawing (pipeline/, platform/: private)
  std::unique_ptr<State> state_;
  TrackSummary summary_;
  std::atomic<bool> stop_requested_{false};
};

}  // namespace xfeat
