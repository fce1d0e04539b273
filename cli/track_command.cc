// `xfeat track`: frames in (image sequence, raw pipe, camera), tracked matches out, continuously.
#include <sys/stat.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/command_line.h"
#include "cli/commands.h"
#include "cli/image_frame.h"
#include "cli/track_drawing.h"
#include "cli/track_pipeline.h"
#include "platform/capture/capture_thread.h"
#include "platform/capture/frame_source_uri.h"
#include "platform/capture/monotonic_clock.h"
#include "platform/capture/open_frame_source.h"
#include "platform/capture/v4l2_device_list.h"
#include "platform/stream/frame_encoder.h"
#include "platform/stream/open_sink.h"
#include "runtime/extractor.h"
#include "runtime/track/tracker.h"

namespace xfeat::cli {
namespace {

constexpr char kHelp[] =
    "usage: xfeat track [--source URI] [--out -|FILE|tcp://HOST:PORT] [--format jsonl|bin]\n"
    "                   [--draw DIR] [--reference-frame N [--star]] [--max-frames N] [--top-k N]\n"
    "                   [--min-cossim C] [--verify none|homography|fundamental] [--quiet]\n"
    "                   [--max-image-pixels N]\n"
    "\n"
    "Extracts XFeat features from every frame, matches each frame to the previous one (or to a\n"
    "reference frame) and streams the tracked matches (docs/stream-format.md).\n"
    "\n"
    "  --source URI     images:DIR            image files in sorted name order\n"
    "                   raw:FILE:WxH:FORMAT   raw GREY|YUYV|UYVY|NV12 frames, FILE - is stdin\n"
    "                   v4l2:/dev/videoN[:WxH[@FPS]]   a V4L2 camera\n"
    "                   libcamera[:INDEX]     a libcamera camera (when built with libcamera)\n"
    "                   default: the first V4L2 camera, if there is one\n"
    "  --out SINK       - (stdout, default), a file, or tcp://HOST:PORT (a server; several clients may\n"
    "                   connect; a slow client loses frames, counted, and never stalls tracking)\n"
    "  --format F       jsonl (default) or bin (binary frames with CRC32)\n"
    "  --draw DIR       write a PNG per frame with track trails into DIR (created if missing)\n"
    "  --reference-frame N   match every frame to frame N and report the homography to it; frames\n"
    "                   before N are read, not tracked\n"
    "  --star           with --reference-frame only: semi-dense XFeat* matches to frame N (match_star:\n"
    "                   scales 0.6 and 1.3, top-k 10000): x, y refined in each frame, prev_x, prev_y\n"
    "                   frame N's cell position, a confidence per match in the stream; frame N's dense\n"
    "                   features are extracted once. Without --reference-frame it is an error: the\n"
    "                   refined points are not keypoints of the next frame, so nothing chains from\n"
    "                   frame to frame. --top-k and --min-cossim do not apply\n"
    "  --max-frames N   stop after N frames\n"
    "  --top-k N        keypoints per frame (default and maximum: the build's capacity)\n"
    "  --min-cossim C   minimum descriptor similarity of a match (default none; 0.82 in reference mode)\n"
    "  --verify G       flag inliers by a RANSAC homography or fundamental matrix (default none)\n"
    "  --quiet          no progress lines on stderr, only the final summary\n"
    "Frames of another size are resized to the graph's frame size; coordinates in the stream are\n"
    "in the source frame's pixels.\n";

struct Summary {
  uint64_t frames = 0;
  uint64_t tracked = 0;  // sum over frames of tracked points
  double seconds = 0;
};

Status make_dir(const std::string& dir) {
  struct stat st;
  if (::stat(dir.c_str(), &st) == 0)
    return S_ISDIR(st.st_mode) ? Status::ok() : Status::error("--draw %s exists and is not a directory", dir.c_str());
  if (::mkdir(dir.c_str(), 0755) != 0) return Status::error("cannot create --draw directory %s", dir.c_str());
  return Status::ok();
}

// Frames come either straight from the source (files: every frame, in order) or, for cameras,
// through a capture thread that always offers the newest frame and counts the ones dropped.
class FrameFeed {
 public:
  Status open(const std::string& uri, int w, int h, const capture::SourceOptions& options) {
    capture::FrameSourceUri parsed;
    Status s = capture::parse_frame_source_uri(uri, &parsed);
    if (s) s = capture::open_frame_source(uri, w, h, &source_, options);
    live_ = parsed.kind == capture::SourceKind::kV4l2 || parsed.kind == capture::SourceKind::kLibcamera;
    if (!s) return s;
    if (live_) {
      thread_ = std::make_unique<capture::CaptureThread>(*source_);
      return thread_->start();
    }
    return source_->start();
  }
  Status next(capture::CapturedFrame* frame) {
    constexpr int kTimeoutMs = 5000;
    return live_ ? thread_->acquire(frame, kTimeoutMs) : source_->next(frame, kTimeoutMs);
  }
  void release(const capture::CapturedFrame& frame) {
    if (live_) thread_->release(frame);
  }
  void stop() {
    if (thread_) thread_->stop();
    if (source_) source_->stop();
  }
  bool live() const { return live_; }
  uint64_t dropped() const { return thread_ ? thread_->stats().dropped : 0; }
  const char* describe() const { return source_ ? source_->describe() : "?"; }

 private:
  std::unique_ptr<capture::FrameSource> source_;
  std::unique_ptr<capture::CaptureThread> thread_;
  bool live_ = false;
};

// Points and the homography from the graph's frame pixels to the source's: p_source = A p_frame
// with A = [to_source_x 0 x0; 0 to_source_y y0; 0 0 1], so H becomes A H A^-1 (scaled to H22 = 1
// as the tracker reports it).
void to_source_pixels(const capture::SourceGeometry& g, TrackFrame* f) {
  for (int i = 0; i < f->count; ++i) {
    TrackedPoint& p = f->points[i];
    p.x = g.x0 + p.x * g.to_source_x;
    p.y = g.y0 + p.y * g.to_source_y;
    p.prev_x = g.x0 + p.prev_x * g.to_source_x;
    p.prev_y = g.y0 + p.prev_y * g.to_source_y;
  }
  if (!f->has_homography) return;
  Eigen::Matrix3d a;
  a << g.to_source_x, 0, g.x0, 0, g.to_source_y, g.y0, 0, 0, 1;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> h(f->homography);
  const Eigen::Matrix3d in_source = a * h * a.inverse();
  h = in_source / in_source(2, 2);
}

Status parse_options(const CommandLine& cl, ExtractorOptions* ex, TrackerOptions* tr, int* reference_frame,
                     int* max_frames) {
  Status s = cl.get_int("--top-k", kDefaultTopK, 1, kDefaultTopK, &ex->top_k);
  if (s) s = cl.get_int("--reference-frame", -1, 0, 1 << 30, reference_frame);
  if (s) s = cl.get_int("--max-frames", 0, 1, 1 << 30, max_frames);
  if (s && *reference_frame >= 0) *tr = TrackerOptions::realtime_demo();
  if (s) s = cl.get_float("--min-cossim", tr->min_cossim, -1.0f, 1.0f, &tr->min_cossim);
  const std::string verify = cl.get("--verify", "none");
  if (verify == "homography")
    tr->verification = GeometryModel::kHomography;
  else if (verify == "fundamental")
    tr->verification = GeometryModel::kFundamental8Point;
  else if (verify != "none" && s)
    s = Status::error("--verify takes none, homography or fundamental, got '%s'", verify.c_str());
  if (s && *reference_frame >= 0 && verify != "none")
    s = Status::error("--verify applies to frame-to-frame tracking; reference-frame mode always fits a homography");
  if (s && cl.has("--star") && *reference_frame < 0)
    s = Status::error("--star tracks to a reference frame only: add --reference-frame N (see --help)");
  if (s && cl.has("--star") && (cl.has("--top-k") || cl.has("--min-cossim")))
    s = Status::error("--star takes neither --top-k nor --min-cossim");
  return s;
}

}  // namespace

int track_command(int argc, char** argv) {
  CommandLine cl;
  Status s = cl.parse(argc, argv,
                      {{"--source", true}, {"--out", true}, {"--format", true}, {"--draw", true},
                       {"--reference-frame", true}, {"--star", false}, {"--max-frames", true}, {"--top-k", true},
                       {"--min-cossim", true}, {"--verify", true}, {"--quiet", false}, kMaxImagePixelsOption,
                       {"--help", false}});
  if (s && cl.has("--help")) {
    std::fputs((std::string(kHelp) + kMaxImagePixelsHelp).c_str(), stdout);
    return 0;
  }
  ExtractorOptions ex_options;
  TrackerOptions tr_options;
  int reference_frame = -1, max_frames = 0;
  if (s) s = parse_options(cl, &ex_options, &tr_options, &reference_frame, &max_frames);
  capture::SourceOptions source_options;
  if (s) s = get_image_limits(cl, &source_options.image_limits);
  stream::StreamFormat format = stream::StreamFormat::kJsonl;
  const std::string format_name = cl.get("--format", "jsonl");
  if (s && format_name == "bin")
    format = stream::StreamFormat::kBinary;
  else if (s && format_name != "jsonl")
    s = Status::error("--format takes jsonl or bin, got '%s'", format_name.c_str());
  if (s && !cl.positionals().empty()) s = Status::error("track takes no positional arguments (see --help)");
  std::string source_uri = cl.get("--source");
  if (s && source_uri.empty()) {
    std::string camera;
    if (!capture::find_default_camera(capture::linux_v4l2_device(), &camera))
      s = Status::error("no --source given and no V4L2 camera found; try --source images:DIR (see --help)");
    source_uri = "v4l2:" + camera;
  }
  const std::string draw_dir = cl.get("--draw");
  if (!s) return fail("track", s);
  if (reference_frame >= 0) tr_options.mode = TrackingMode::kReferenceFrame;

  const std::unique_ptr<TrackPipeline> pipeline =
      cl.has("--star") ? make_star_track_pipeline() : make_sparse_track_pipeline(ex_options, tr_options);
  FrameFeed feed;
  s = feed.open(source_uri, pipeline->frame_width(), pipeline->frame_height(), source_options);
  // The first frame is read before any output exists, so a source that fails at once (missing
  // device, unreadable first image) leaves no empty stream file or drawing directory behind.
  capture::CapturedFrame frame;
  if (s) s = feed.next(&frame);
  if (s && !draw_dir.empty()) s = make_dir(draw_dir);
  std::unique_ptr<stream::MatchSink> sink;
  if (s) s = stream::open_sink(cl.get("--out", "-").c_str(), stream::SinkOptions{}, &sink);
  if (!s) {
    feed.stop();
    return fail("track", s);
  }
  const bool quiet = cl.has("--quiet");
  if (!quiet) std::fprintf(stderr, "xfeat track: %s -> %s (%s)\n", feed.describe(), sink->uri(), format_name.c_str());

  TrackFrame out(pipeline->capacity());
  stream::FrameEncoder encoder(format, pipeline->capacity(),
                               stream::JsonlOptions{tr_options.mode == TrackingMode::kReferenceFrame});
  TrackDrawing drawing;
  Summary sum;
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;
  for (uint64_t index = 0; s && !frame.end_of_stream; ++index) {
    const int64_t got_us = capture::monotonic_us();
    const bool before_reference = reference_frame >= 0 && index < static_cast<uint64_t>(reference_frame);
    if (!before_reference) {  // frames before the reference are read, not tracked
      s = pipeline->track(frame.image, reference_frame >= 0 && index == static_cast<uint64_t>(reference_frame), &out);
      if (s && !draw_dir.empty()) {
        char name[64];
        std::snprintf(name, sizeof name, "/frame_%06llu.png", static_cast<unsigned long long>(index));
        s = drawing.draw_and_write(frame.image, out, draw_dir + name);
      }
      if (s) {
        out.frame = index;
        out.t_capture_us = frame.t_capture_us;
        to_source_pixels(frame.source, &out);
        // Cameras stamp frames with CLOCK_MONOTONIC, so latency is capture to output; files have no
        // capture clock, so it is read to output.
        const int64_t now_us = capture::monotonic_us();
        out.latency_ms = static_cast<float>((now_us - (feed.live() ? frame.t_capture_us : got_us)) / 1000.0);
        s = encoder.encode(out);
      }
      if (s) s = sink->write(encoder.data(), encoder.size());
      if (s) {
        ++sum.frames;
        sum.tracked += out.count;
      }
    }
    feed.release(frame);
    const auto now = std::chrono::steady_clock::now();
    if (s && !quiet && now - last_progress > std::chrono::seconds(2)) {
      last_progress = now;
      std::fprintf(stderr, "xfeat track: frame %llu, %d tracks, %.1f FPS\n", static_cast<unsigned long long>(index),
                   out.count, sum.frames / std::chrono::duration<double>(now - start).count());
    }
    if (s && max_frames > 0 && index + 1 >= static_cast<uint64_t>(max_frames)) break;
    if (s) s = feed.next(&frame);
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Per-client figures first: close() frees the client slots.
  const stream::SinkStats stats = sink->stats();
  const Status closed = sink->close();
  feed.stop();
  if (s && !closed) s = closed;

  const uint64_t ids = pipeline->track_ids();
  std::fprintf(stderr,
               "xfeat track: %llu frames in %.2f s (%.2f FPS), %.1f tracks/frame, mean track length %.2f frames, "
               "%llu camera frames dropped; sink %s: %llu frames sent, %llu lost by slow clients\n",
               static_cast<unsigned long long>(sum.frames), sum.seconds, sum.frames / std::max(sum.seconds, 1e-9),
               sum.frames ? double(sum.tracked) / sum.frames : 0.0, ids ? double(sum.tracked) / ids : 0.0,
               static_cast<unsigned long long>(feed.dropped()), sink->uri(),
               static_cast<unsigned long long>(stats.frames_sent), static_cast<unsigned long long>(stats.frames_dropped));
  for (int c = 0; c < stats.client_count; ++c)
    std::fprintf(stderr, "  client %d %s: %llu sent, %llu lost\n", stats.clients[c].id, stats.clients[c].peer,
                 static_cast<unsigned long long>(stats.clients[c].frames_sent),
                 static_cast<unsigned long long>(stats.clients[c].frames_dropped));
  if (!s) return fail("track", s);
  return 0;
}

}  // namespace xfeat::cli
