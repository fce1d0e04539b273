// `xfeat bench`: extraction time on this machine, as numbers (medians, never pass/fail).
#include <dirent.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "bench/bench_frames.h"
#include "bench/match_bench.h"
#include "bench/star_bench.h"
#include "cli/command_line.h"
#include "cli/commands.h"
#include "cli/image_frame.h"
#include "xfeat/extractor.h"
#include "runtime/threads/thread_pool.h"
#include "runtime/track/lk_tracker.h"
#include "xfeat/tracker.h"
#include "xfeat_model.h"

namespace xfeat::cli {
namespace {

constexpr char kHelp[] =
    "usage: xfeat bench [--size WxH] [--threads N] [--frames N] [--warmup N] [--image FILE]\n"
    "                   [--extract-only | --end-to-end-only | --match-only | --star] [--tracker lk|mnn]\n"
    "                   [--json]\n"
    "\n"
    "Times this build on this machine, as numbers (medians, never pass/fail):\n"
    "  extraction  the extractor (network and keypoint selection) on one frame, N times: median and\n"
    "              90th percentile per frame, and each layer's median time with the kernel it runs\n"
    "  end to end  N frames of a sequence, each extracted, matched to the previous frame and tracked\n"
    "              (the `xfeat track` loop without I/O): median, p90 and FPS, and the tracking step\n"
    "              alone (everything after extraction): median\n"
    "and the arena bytes, peak RSS and the kernels the generated graph calls.\n"
    "  --size WxH     frame size; graphs are fixed at build time (XFEAT_FRAME_SIZE), so only the\n"
    "                 built size exists and any other is an error (default: the built size)\n"
    "  --threads N    threads each layer is split over (default: all cores)\n"
    "  --frames N     timed frames of each part (default 50)\n"
    "  --warmup N     untimed frames before each part (default 3)\n"
    "  --image FILE   frame to use (default $XFEAT_SHARED/golden/tum_00.pgm, else a synthetic pattern);\n"
    "                 the end-to-end sequence is $XFEAT_SHARED/data/tum_fr2_desk by default, else\n"
    "                 this frame shifted a few pixels per frame\n"
    "  --extract-only only the extraction part: each frame's work is one extract() (post-processing\n"
    "                 included) and nothing else, e.g. to count one extraction's instructions as the\n"
    "                 difference of --frames 2 and --frames 1 runs with --warmup 0\n"
    "  --tracker T    the end-to-end part's tracker, as xfeat track's: lk (default) or mnn\n"
    "  --end-to-end-only  only the end-to-end part (its first frame has nothing to match, so one\n"
    "                 end-to-end frame is the difference of --frames 3 and --frames 2 runs)\n"
    "  --match-only   only the global MNN matcher: the frame and its partner (golden/tum_05.pgm for the\n"
    "                 default frame, else the frame shifted a few pixels) are extracted once, then each\n"
    "                 frame's work is one MnnMatcher::match() of their keypoints on --threads threads\n"
    "  --json         one JSON object on stdout instead of text\n"
    "  --star         XFeat* instead: time per frame pair (N pairs), the default frame paired with\n"
    "                 golden/tum_05.pgm, an --image with a copy of itself shifted by a few pixels\n";

const char* arch_name() {
#if defined(__aarch64__)
  return "aarch64";
#elif defined(__x86_64__)
  return "x86_64";
#else
  return "unknown";
#endif
}

// A textured frame for machines without the shared goldens: timing does not depend on content
// much, except through the number of keypoints, which a textured pattern keeps realistic.
image::GrayImage synthetic_frame(int w, int h) {
  image::GrayImage img;
  img.width = w;
  img.height = h;
  img.pixels.resize(static_cast<size_t>(w) * h);
  uint32_t state = 12345;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      state = state * 1664525u + 1013904223u;
      const int checker = ((x / 24 + y / 24) & 1) ? 180 : 60;
      img.pixels[static_cast<size_t>(y) * w + x] = static_cast<uint8_t>(checker + (state >> 28));
    }
  return img;
}

std::string shared_dir() {
  const char* shared = std::getenv("XFEAT_SHARED");
  return shared && *shared ? shared : "../shared";
}

bool file_exists(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (f) std::fclose(f);
  return f != nullptr;
}

// The PNG files of a directory, sorted by name (TUM names are timestamps).
std::vector<std::string> png_files(const std::string& dir) {
  std::vector<std::string> files;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d)) {
      const std::string name = e->d_name;
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".png") == 0) files.push_back(dir + "/" + name);
    }
    ::closedir(d);
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Per-op times of one run of the graph, from the generated code's after_op hook: the time
// between two calls is one op's (on all threads, up to its barrier).
struct LayerClock {
  std::vector<double> ms;  // [op_count] of the last frame
  std::chrono::steady_clock::time_point last;
  void start() { last = std::chrono::steady_clock::now(); }
  static void after_op(void* user, int op) {
    auto* self = static_cast<LayerClock*>(user);
    const auto now = std::chrono::steady_clock::now();
    self->ms[op] = std::chrono::duration<double, std::milli>(now - self->last).count();
    self->last = now;
  }
};

std::string json_escape(const std::string& v) {
  std::string out;
  for (char c : v) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

// The distinct kernels the graph calls, in first-use order.
std::vector<std::string> kernel_names(const GraphDesc& g) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (int i = 0; i < g.op_count; ++i)
    if (seen.insert(g.ops[i].kernel).second) names.push_back(g.ops[i].kernel);
  return names;
}

}  // namespace

int bench_command(int argc, char** argv) {
  CommandLine cl;
  Status s = cl.parse(argc, argv, {{"--frames", true}, {"--warmup", true}, {"--image", true}, {"--json", false},
                                   {"--star", false}, {"--tracker", true}, {"--size", true}, {"--threads", true},
                                   {"--extract-only", false}, {"--match-only", false}, {"--end-to-end-only", false},
                                   {"--help", false}});
  if (s && cl.has("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  int frames = 0, warmup = 0;
  if (s) s = cl.get_int("--frames", 50, 1, 1000000, &frames);
  if (s) s = cl.get_int("--warmup", 3, 0, 1000000, &warmup);
  int threads = 0;
  if (s) s = cl.get_int("--threads", 0, 1, 256, &threads);
  if (s && !cl.positionals().empty()) s = Status::error("bench takes no positional arguments (see --help)");
  const GraphDesc& graph = model::default_graph();
  if (s && cl.has("--size")) {
    const std::string size = cl.get("--size");
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(size.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0)
      s = Status::error("--size takes WxH, got '%s'", size.c_str());
    else if (w != graph.frame_w || h != graph.frame_h)
      s = Status::error("this build has graphs for %dx%d frames only: the frame size is fixed at build time by "
                        "XFEAT_FRAME_SIZE (rebuild with -DXFEAT_FRAME_SIZE=%dx%d to bench %dx%d)",
                        graph.frame_w, graph.frame_h, w, h, w, h);
  }
  if (s && int(cl.has("--star")) + int(cl.has("--extract-only")) + int(cl.has("--match-only")) +
                   int(cl.has("--end-to-end-only")) > 1)
    s = Status::error("--star, --extract-only, --end-to-end-only and --match-only do not combine");
  if (!s) return fail("bench", s);

  ExtractorOptions options;
  options.threads = threads;  // 0: all cores
  Extractor extractor(graph, options);
  std::string source = cl.get("--image");
  if (source.empty() && file_exists(shared_dir() + "/golden/tum_00.pgm")) source = shared_dir() + "/golden/tum_00.pgm";
  ImageFrame img;
  if (source.empty()) {
    img.frame = synthetic_frame(extractor.frame_width(), extractor.frame_height());
    source = "synthetic";
  } else {
    s = load_image_frame(source, extractor.frame_width(), extractor.frame_height(), &img);
    if (!s) return fail("bench", s);
  }

  // The default frame's golden partner when that frame is the golden tum_00.
  const std::string golden_suffix = "/golden/tum_00.pgm";
  std::string partner;
  if (cl.get("--image").empty() && source.size() > golden_suffix.size() &&
      source.compare(source.size() - golden_suffix.size(), golden_suffix.size(), golden_suffix) == 0)
    partner = source.substr(0, source.size() - golden_suffix.size()) + "/golden/tum_05.pgm";
  if (cl.has("--star")) return star_bench(img, source, partner, frames, warmup, cl.has("--json"));
  if (cl.has("--match-only")) return match_bench(extractor, img, source, partner, frames, warmup, cl.has("--json"));

  const GraphDesc& g = extractor.graph();
  const bool extract_only = cl.has("--extract-only");

  // Extraction: one frame, `frames` times, with the per-op hook on.
  LayerClock clock;
  clock.ms.assign(static_cast<size_t>(g.op_count), 0.0);
  const RunHooks hooks{LayerClock::after_op, &clock};
  extractor.set_run_hooks(&hooks);
  Features features;
  std::vector<double> ms;
  std::vector<std::vector<double>> layer_ms(static_cast<size_t>(g.op_count));
  std::vector<double> graph_ms;  // sum of the ops: the network without keypoint selection
  ms.reserve(static_cast<size_t>(frames));
  for (auto& v : layer_ms) v.reserve(static_cast<size_t>(frames));
  const int extraction_frames = cl.has("--end-to-end-only") ? 0 : warmup + frames;
  for (int i = 0; i < extraction_frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    clock.start();
    s = extractor.extract(image::view_of(img.frame), features);
    const auto t1 = std::chrono::steady_clock::now();
    if (!s) return fail("bench", s);
    if (i < warmup) continue;
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    double sum = 0;
    for (int op = 0; op < g.op_count; ++op) {
      layer_ms[op].push_back(clock.ms[op]);
      sum += clock.ms[op];
    }
    graph_ms.push_back(sum);
  }
  extractor.set_run_hooks(nullptr);
  // --end-to-end-only runs no extraction part: its figures are 0.
  const auto median_or_zero = [](const std::vector<double>& v) { return v.empty() ? 0.0 : percentile(v, 0.5); };
  const double median = median_or_zero(ms), p90 = ms.empty() ? 0.0 : percentile(ms, 0.9);
  const double network_median = median_or_zero(graph_ms);
  const int keypoints = features.count;

  // End to end: a sequence, each frame extracted, matched to the previous one and tracked.
  double e2e_median = 0, e2e_p90 = 0, matches_median = 0, track_median = 0;
  const std::string tracker_name = cl.get("--tracker", "lk");
  std::string sequence;
  if (!extract_only) {
    std::vector<image::GrayImage> seq;
    const std::string tum = shared_dir() + "/data/tum_fr2_desk";
    const std::vector<std::string> files = cl.get("--image").empty() ? png_files(tum) : std::vector<std::string>();
    if (files.size() >= 2) {
      for (const std::string& f : files) {
        ImageFrame loaded;
        s = load_image_frame(f, extractor.frame_width(), extractor.frame_height(), &loaded);
        if (!s) return fail("bench", s);
        seq.push_back(std::move(loaded.frame));
      }
      sequence = tum + " (" + std::to_string(files.size()) + " frames, cycled)";
    } else {
      for (int k = 0; k < 8; ++k) seq.push_back(shifted_frame(img.frame, 2 * k, k));  // a slow pan
      sequence = source + " shifted 2 px right, 1 px down per frame (8 frames, cycled)";
    }
    if (tracker_name != "lk" && tracker_name != "mnn")
      return fail("bench", Status::error("--tracker takes lk or mnn, got '%s'", tracker_name.c_str()));
    const bool lk = tracker_name == "lk";
    Tracker tracker(TrackerOptions{}, &extractor.pool());  // as `xfeat track`: the matcher on the extractor's threads
    LkTrackerOptions lk_options;
    lk_options.max_width = extractor.frame_width(), lk_options.max_height = extractor.frame_height();
    LkTracker lk_tracker(lk_options, &extractor.pool());
    TrackFrame tracked(tracker.capacity());
    std::vector<double> e2e, matches, tracking;
    e2e.reserve(static_cast<size_t>(frames));
    tracking.reserve(static_cast<size_t>(frames));
    for (int i = 0; i < warmup + frames; ++i) {
      const image::GrayImage& frame = seq[static_cast<size_t>(i) % seq.size()];
      // A cycled sequence jumps back to its start: forget the frame before, as at a cut.
      if (i % seq.size() == 0) tracker.reset(), lk_tracker.reset();
      const auto t0 = std::chrono::steady_clock::now();
      s = extractor.extract(image::view_of(frame), features);
      const auto extracted = std::chrono::steady_clock::now();
      if (s) s = lk ? lk_tracker.update(features, image::view_of(frame), &tracked) : tracker.update(features, &tracked);
      const auto t1 = std::chrono::steady_clock::now();
      if (!s) return fail("bench", s);
      if (i < warmup || i % seq.size() == 0) continue;  // a first frame has nothing to match
      e2e.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      tracking.push_back(std::chrono::duration<double, std::milli>(t1 - extracted).count());
      matches.push_back(tracked.count);
    }
    if (e2e.empty()) return fail("bench", Status::error("--frames %d is too few for the end-to-end part", frames));
    e2e_median = percentile(e2e, 0.5);
    e2e_p90 = percentile(e2e, 0.9);
    matches_median = percentile(matches, 0.5);
    track_median = percentile(tracking, 0.5);
  }
  const double fps = 1000.0 / (extract_only ? median : e2e_median);

  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  const std::vector<std::string> kernels = kernel_names(g);
  if (cl.has("--json")) {
    std::printf("{\"frame_size\": \"%dx%d\", \"network_size\": \"%dx%d\", \"arch\": \"%s\", \"threads\": %d, ",
                g.frame_w, g.frame_h, g.net_w, g.net_h, arch_name(), extractor.threads());
    std::printf("\"kernels\": [");
    for (size_t k = 0; k < kernels.size(); ++k) std::printf("%s\"%s\"", k ? ", " : "", kernels[k].c_str());
    std::printf("], \"frames\": %d, \"warmup\": %d, \"extract_ms_median\": %.3f, \"extract_ms_p90\": %.3f, "
                "\"network_ms_median\": %.3f, \"keypoints\": %d, ",
                frames, warmup, median, p90, network_median, keypoints);
    if (extract_only)
      std::printf("\"extract_only\": true, \"fps\": %.2f, ", fps);
    else
      std::printf("\"extract_only\": false, \"e2e_ms_median\": %.3f, \"e2e_ms_p90\": %.3f, \"fps\": %.2f, "
                  "\"matches_median\": %.0f, \"tracker\": \"%s\", \"track_ms_median\": %.3f, \"sequence\": \"%s\", ",
                  e2e_median, e2e_p90, fps, matches_median, tracker_name.c_str(), track_median,
                  json_escape(sequence).c_str());
    std::printf("\"arena_bytes\": %zu, \"scratch_bytes\": %zu, \"peak_rss_kb\": %ld, \"image\": \"%s\", \"layers\": [",
                g.arena_bytes, extractor.scratch_bytes(), usage.ru_maxrss, json_escape(source).c_str());
    for (int op = 0; op < g.op_count; ++op) {
      const GraphOp& o = g.ops[op];
      std::printf("%s{\"name\": \"%s\", \"kind\": \"%s\", \"kernel\": \"%s\", \"shape\": \"%dx%dx%d\", "
                  "\"split\": \"%s\", \"ms_median\": %.4f}",
                  op ? ", " : "", json_escape(o.name).c_str(), o.kind, o.kernel, o.c, o.h, o.w, o.split,
                  median_or_zero(layer_ms[op]));
    }
    std::printf("]}\n");
  } else {
    std::printf("xfeat bench: %s, %dx%d frame (network %dx%d), %s, %d thread%s\n", source.c_str(), g.frame_w,
                g.frame_h, g.net_w, g.net_h, arch_name(), extractor.threads(), extractor.threads() == 1 ? "" : "s");
    std::printf("  kernels:");
    for (const std::string& k : kernels) std::printf(" %s", k.c_str());
    std::printf("\n");
    if (!ms.empty())
      std::printf("  extract: median %.2f ms, p90 %.2f ms over %d frames (%.1f FPS), %d keypoints; network %.2f ms, "
                  "keypoint selection %.2f ms\n",
                  median, p90, frames, 1000.0 / median, keypoints, network_median, median - network_median);
    if (!extract_only)
      std::printf("  end to end (extract, track from previous, --tracker %s): median %.2f ms, p90 %.2f ms (%.1f FPS), "
                  "%.0f tracked points, tracking step median %.2f ms; sequence %s\n",
                  tracker_name.c_str(), e2e_median, e2e_p90, fps, matches_median, track_median, sequence.c_str());
    std::printf("  arena %zu bytes, keypoint scratch %zu bytes, peak RSS %ld kB\n", g.arena_bytes,
                extractor.scratch_bytes(), usage.ru_maxrss);
    if (!ms.empty()) std::printf("  per layer (median ms; split over threads by):\n");
    for (int op = 0; !ms.empty() && op < g.op_count; ++op) {
      const GraphOp& o = g.ops[op];
      const double t = median_or_zero(layer_ms[op]);
      std::printf("    %2d %-20s %-22s %-32s %3dx%3dx%3d %-12s %8.3f %5.1f%%\n", op, o.name, o.kind, o.kernel, o.c,
                  o.h, o.w, o.split, t, 100.0 * t / median);
    }
  }
  return 0;
}

}  // namespace xfeat::cli
