// `xfeat track`: frames in (image sequence, raw pipe, camera), tracked matches out, continuously.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "cli/command_line.h"
#include "cli/commands.h"
#include "cli/image_frame.h"
#include "xfeat/pipeline.h"
#include "pipeline/stop_signals.h"
#include "pipeline/live_view.h"
#include "platform/capture/v4l2_device_list.h"

namespace xfeat::cli {
namespace {

constexpr char kHelp[] =
    "usage: xfeat track [--source URI] [--out -|FILE|tcp://HOST:PORT] [--format jsonl|bin]\n"
    "                   [--draw DIR] [--tracker lk|mnn] [--reference-frame N [--star]] [--max-frames N]\n"
    "                   [--top-k N] [--min-cossim C] [--verify none|homography|fundamental]\n"
    "                   [--source-timeout S] [--quiet] [--max-image-pixels N]\n"
    "                   [--view HOST:PORT [--view-fps N]] [--loop] [--fps F]\n"
    "\n"
    "Extracts XFeat features from every frame, tracks them from the previous frame (or matches each\n"
    "frame to a reference frame) and streams the tracked points (docs/stream-format.md).\n"
    "\n"
    "  --source URI     images:DIR            image files in sorted name order\n"
    "                   raw:FILE:WxH:FORMAT   raw GREY|YUYV|UYVY|NV12 frames, FILE - is stdin\n"
    "                   v4l2:/dev/videoN[:WxH[@FPS]]   a V4L2 camera\n"
    "                   libcamera[:INDEX]     a libcamera camera (when built with libcamera)\n"
    "                   default: the first V4L2 camera, if there is one\n"
    "  --out SINK       - (stdout, default), a file, or tcp://HOST:PORT (a server; several clients may\n"
    "                   connect; a slow client loses frames, counted, and never stalls tracking; one\n"
    "                   that stops reading for 5 s is evicted, and a new client beyond the limit of 4\n"
    "                   takes the slot of the one furthest behind)\n"
    "  --format F       jsonl (default) or bin (binary frames with CRC32)\n"
    "  --draw DIR       write a PNG per frame with track trails into DIR (created if missing),\n"
    "                   drawn anti-aliased from the sub-pixel positions\n"
    "  --tracker T      lk (default): sub-pixel Lucas-Kanade tracks from frame to frame, confirmed\n"
    "                   by XFeat keypoints near them, re-found by descriptor matching after fast\n"
    "                   motion or a cut, RANSAC outliers dropped; new tracks start on unclaimed\n"
    "                   keypoints. mnn: each frame's keypoints matched to the previous frame's by\n"
    "                   mutual nearest neighbours, as the published XFeat (positions are keypoints)\n"
    "  --reference-frame N   match every frame to frame N and report the homography to it; frames\n"
    "                   before N are read, not tracked (matches: --tracker lk does not apply)\n"
    "  --star           with --reference-frame only: semi-dense XFeat* matches to frame N (match_star:\n"
    "                   scales 0.6 and 1.3, top-k 10000): x, y refined in each frame, prev_x, prev_y\n"
    "                   frame N's cell position, a confidence per match in the stream; frame N's dense\n"
    "                   features are extracted once. Without --reference-frame it is an error: the\n"
    "                   refined points are not keypoints of the next frame, so nothing chains from\n"
    "                   frame to frame. --top-k and --min-cossim do not apply\n"
    "  --max-frames N   stop after N frames\n"
    "  --top-k N        keypoints per frame (default and maximum: the build's capacity)\n"
    "  --min-cossim C   mnn: minimum descriptor similarity of a match (default none; 0.82 in reference\n"
    "                   mode); lk: of a confirming keypoint to its track (default 0.7)\n"
    "  --verify G       mnn: flag inliers by a RANSAC homography or fundamental matrix (default\n"
    "                   none); lk: drop the outliers of this model from the tracks (default\n"
    "                   fundamental)\n"
    "  --source-timeout S   seconds without a new frame after which the source counts as stalled:\n"
    "                   an error that ends the run (default 5; raw pipes, cameras)\n"
    "  --quiet          no progress lines on stderr, only the final summary\n"
    "  --view HOST:PORT serve a live view at http://HOST:PORT/: the frame with track trails, FPS,\n"
    "                   latency and counters, in any browser (README, \"Live view\"). HOST defaults\n"
    "                   to 127.0.0.1; 0.0.0.0 serves every interface. A slow browser loses view frames\n"
    "                   (counted), never tracking frames; at most 8 viewers\n"
    "  --view-fps N     view frames per second sent to browsers (default 10, 1..60)\n"
    "  --loop           file sources: start over at the end (until --max-frames or a signal)\n"
    "  --fps F          file sources: read at most F frames per second (default: as fast as tracking)\n"
    "SIGINT and SIGTERM (Ctrl-C, systemctl stop) stop cleanly: the current frame is finished and\n"
    "sent, the sink flushed and closed, the summary printed, exit status 0. A second signal kills.\n"
    "Frames of another size are resized to the graph's frame size; coordinates in the stream are\n"
    "in the source frame's pixels.\n";

// --tracker: lk unless a reference-frame mode asks for matches.
Status parse_tracker(const CommandLine& cl, bool* lk) {
  const std::string tracker = cl.get("--tracker", cl.has("--reference-frame") ? "mnn" : "lk");
  if (tracker != "lk" && tracker != "mnn") return Status::error("--tracker takes lk or mnn, got '%s'", tracker.c_str());
  *lk = tracker == "lk";
  if (*lk && cl.has("--reference-frame"))
    return Status::error("--reference-frame matches frames to a reference: use it with --tracker mnn");
  return Status::ok();
}

// --verify's model (`fallback` when absent): none, homography or fundamental (8-point).
Status parse_verify(const CommandLine& cl, const char* fallback, GeometryModel* model) {
  const std::string verify = cl.get("--verify", fallback);
  if (verify == "none")
    *model = GeometryModel::kNone;
  else if (verify == "homography")
    *model = GeometryModel::kHomography;
  else if (verify == "fundamental")
    *model = GeometryModel::kFundamental8Point;
  else
    return Status::error("--verify takes none, homography or fundamental, got '%s'", verify.c_str());
  return Status::ok();
}

// What the command line sets of the lk tracker: the same --min-cossim and --verify, other defaults.
Status parse_lk_options(const CommandLine& cl, LkTrackerOptions* lk) {
  Status s = cl.get_float("--min-cossim", lk->min_cossim, -1.0f, 1.0f, &lk->min_cossim);
  if (s) s = parse_verify(cl, "fundamental", &lk->verification);
  return s;
}

Status parse_options(const CommandLine& cl, ExtractorOptions* ex, TrackerOptions* tr, int* reference_frame,
                     int* max_frames) {
  Status s = cl.get_int("--top-k", kDefaultTopK, 1, kDefaultTopK, &ex->top_k);
  if (s) s = cl.get_int("--reference-frame", -1, 0, 1 << 30, reference_frame);
  if (s) s = cl.get_int("--max-frames", 0, 1, 1 << 30, max_frames);
  if (s && *reference_frame >= 0) *tr = TrackerOptions::realtime_demo();
  if (s) s = cl.get_float("--min-cossim", tr->min_cossim, -1.0f, 1.0f, &tr->min_cossim);
  const GeometryModel before = tr->verification;
  if (s) s = parse_verify(cl, "none", &tr->verification);
  if (*reference_frame >= 0) tr->verification = before;  // the demo's homography, not a --verify
  if (s && *reference_frame >= 0 && cl.get("--verify", "none") != "none")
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
                       {"--min-cossim", true}, {"--verify", true}, {"--tracker", true}, {"--source-timeout", true},
                       {"--quiet", false}, kMaxImagePixelsOption, {"--view", true}, {"--view-fps", true},
                       {"--loop", false}, {"--fps", true},
                       {"--help", false}});
  if (s && cl.has("--help")) {
    std::fputs((std::string(kHelp) + kMaxImagePixelsHelp).c_str(), stdout);
    return 0;
  }
  ExtractorOptions ex_options;
  TrackerOptions tr_options;
  int reference_frame = -1, max_frames = 0;
  LkTrackerOptions lk_options;
  bool lk = false;
  if (s) s = parse_tracker(cl, &lk);
  if (s) s = parse_options(cl, &ex_options, &tr_options, &reference_frame, &max_frames);
  capture::SourceOptions source_options;
  if (s) s = get_image_limits(cl, &source_options.image_limits);
  if (s && lk) s = parse_lk_options(cl, &lk_options);
  stream::StreamFormat format = stream::StreamFormat::kJsonl;
  const std::string format_name = cl.get("--format", "jsonl");
  if (s && format_name == "bin")
    format = stream::StreamFormat::kBinary;
  else if (s && format_name != "jsonl")
    s = Status::error("--format takes jsonl or bin, got '%s'", format_name.c_str());
  if (s && !cl.positionals().empty()) s = Status::error("track takes no positional arguments (see --help)");
  float source_timeout_s = capture::kDefaultSourceTimeoutMs / 1000.0f;
  if (s) s = cl.get_float("--source-timeout", source_timeout_s, 0.001f, 1e6f, &source_timeout_s);
  std::string source_uri = cl.get("--source");
  if (s && source_uri.empty()) {
    std::string camera;
    if (!capture::find_default_camera(capture::linux_v4l2_device(), &camera))
      s = Status::error("no --source given and no V4L2 camera found; try --source images:DIR (see --help)");
    source_uri = "v4l2:" + camera;
  }
  view::ViewOptions view_options;
  if (s && cl.has("--view")) s = view::parse_view_address(cl.get("--view"), &view_options);
  if (s) s = cl.get_int("--view-fps", view_options.fps, 1, 60, &view_options.fps);
  if (s && cl.has("--view-fps") && !cl.has("--view")) s = Status::error("--view-fps needs --view HOST:PORT");
  float pace_fps = 0;
  if (s) s = cl.get_float("--fps", 0.0f, 0.01f, 1000.0f, &pace_fps);
  if (!s) return fail("track", s);

  TrackSessionOptions options;
  options.source = source_uri;
  options.source_options = source_options;
  options.sink = cl.get("--out", "-");
  options.format = format;
  options.draw_dir = cl.get("--draw");
  options.extractor = ex_options;
  options.tracker = tr_options;
  options.use_lk = lk;
  options.lk_tracker = lk_options;
  options.reference_frame = reference_frame;
  options.star = cl.has("--star");
  options.max_frames = static_cast<uint64_t>(max_frames);
  options.source_timeout_ms = static_cast<int>(std::lround(source_timeout_s * 1000.0f));
  options.loop = cl.has("--loop");
  options.pace_fps = pace_fps;
  TrackSession session;
  // Before open(): a signal while the first frame is awaited stops cleanly too.
  const StopSignals signals(&session);
  s = session.open(options);
  if (!s) return fail("track", s);
  LiveView live_view;
  if (cl.has("--view")) {
    s = live_view.start(view_options, session, reference_frame >= 0);
    if (!s) {
      session.close();
      return fail("track", s);
    }
    session.add_observer(&live_view);
  }
  const bool quiet = cl.has("--quiet");
  if (!quiet)
    std::fprintf(stderr, "xfeat track: %s -> %s (%s)\n", session.source_name(), session.sink_name(), format_name.c_str());
  if (cl.has("--view")) std::fprintf(stderr, "xfeat track: live view at %s\n", live_view.url());

  auto last_progress = std::chrono::steady_clock::now();
  while (s && !session.done()) {
    s = session.step();
    const auto now = std::chrono::steady_clock::now();
    if (s && !quiet && now - last_progress > std::chrono::seconds(2)) {
      last_progress = now;
      std::fprintf(stderr, "xfeat track: frame %llu, %d tracks, %.1f FPS\n",
                   static_cast<unsigned long long>(session.summary().frames), session.last_count(),
                   session.fps_so_far());
    }
  }
  const Status closed = session.close();
  if (s && !closed) s = closed;
  live_view.stop();
  if (signals.received() != 0)
    std::fprintf(stderr, "xfeat track: stopped by %s\n", signals.received() == SIGINT ? "SIGINT" : "SIGTERM");

  const TrackSummary& sum = session.summary();
  std::fprintf(stderr,
               "xfeat track: %llu frames in %.2f s (%.2f FPS), %.1f tracks/frame, mean track length %.2f frames, "
               "%llu camera frames dropped; sink %s: %llu frames sent, %llu lost by slow clients, %llu clients "
               "evicted\n",
               static_cast<unsigned long long>(sum.frames), sum.seconds, sum.fps(), sum.tracks_per_frame(),
               sum.mean_track_length(), static_cast<unsigned long long>(sum.camera_dropped), session.sink_name(),
               static_cast<unsigned long long>(sum.sink.frames_sent),
               static_cast<unsigned long long>(sum.sink.frames_dropped),
               static_cast<unsigned long long>(sum.sink.clients_evicted));
  for (int c = 0; c < sum.sink.client_count; ++c)
    std::fprintf(stderr, "  client %d %s: %llu sent, %llu lost\n", sum.sink.clients[c].id, sum.sink.clients[c].peer,
                 static_cast<unsigned long long>(sum.sink.clients[c].frames_sent),
                 static_cast<unsigned long long>(sum.sink.clients[c].frames_dropped));
  live_view.print_summary(stderr);
  if (!s) return fail("track", s);
  return 0;
}

}  // namespace xfeat::cli
