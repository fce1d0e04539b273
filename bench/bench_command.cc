// `xfeat bench`: extraction time on this machine, as numbers (medians, never pass/fail).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli/command_line.h"
#include "cli/commands.h"
#include "bench/star_bench.h"
#include "cli/image_frame.h"
#include "runtime/extractor.h"
#include "xfeat_model.h"

namespace xfeat::cli {
namespace {

constexpr char kHelp[] =
    "usage: xfeat bench [--frames N] [--warmup N] [--image FILE] [--star] [--json]\n"
    "\n"
    "Runs the extractor (network and keypoint selection) on one frame N times, single thread,\n"
    "and reports the median and 90th percentile time per frame, arena bytes and peak RSS.\n"
    "  --frames N     timed frames (default 50)\n"
    "  --warmup N     untimed frames first (default 3)\n"
    "  --image FILE   frame to use (default $XFEAT_SHARED/golden/tum_00.pgm, else a synthetic pattern)\n"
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

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

int bench_command(int argc, char** argv) {
  CommandLine cl;
  Status s = cl.parse(argc, argv, {{"--frames", true}, {"--warmup", true}, {"--image", true}, {"--json", false},
                                   {"--star", false}, {"--help", false}});
  if (s && cl.has("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  int frames = 0, warmup = 0;
  if (s) s = cl.get_int("--frames", 50, 1, 1000000, &frames);
  if (s) s = cl.get_int("--warmup", 3, 0, 1000000, &warmup);
  if (s && !cl.positionals().empty()) s = Status::error("bench takes no positional arguments (see --help)");
  if (!s) return fail("bench", s);

  Extractor extractor(model::default_graph());
  std::string source = cl.get("--image");
  if (source.empty()) {
    const char* shared = std::getenv("XFEAT_SHARED");
    const std::string golden = std::string(shared && *shared ? shared : "../shared") + "/golden/tum_00.pgm";
    if (FILE* f = std::fopen(golden.c_str(), "rb")) {
      std::fclose(f);
      source = golden;
    }
  }
  ImageFrame img;
  if (source.empty()) {
    img.frame = synthetic_frame(extractor.frame_width(), extractor.frame_height());
    source = "synthetic";
  } else {
    s = load_image_frame(source, extractor.frame_width(), extractor.frame_height(), &img);
    if (!s) return fail("bench", s);
  }

  if (cl.has("--star")) {
    // The default frame's golden partner when that frame is the golden tum_00.
    const std::string golden_suffix = "/golden/tum_00.pgm";
    std::string partner;
    if (cl.get("--image").empty() && source.size() > golden_suffix.size() &&
        source.compare(source.size() - golden_suffix.size(), golden_suffix.size(), golden_suffix) == 0)
      partner = source.substr(0, source.size() - golden_suffix.size()) + "/golden/tum_05.pgm";
    return star_bench(img, source, partner, frames, warmup, cl.has("--json"));
  }

  Features features;
  std::vector<double> ms;
  for (int i = 0; i < warmup + frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    s = extractor.extract(image::view_of(img.frame), features);
    const auto t1 = std::chrono::steady_clock::now();
    if (!s) return fail("bench", s);
    if (i >= warmup) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  const double median = percentile(ms, 0.5), p90 = percentile(ms, 0.9);
  const GraphDesc& g = extractor.graph();
  if (cl.has("--json")) {
    std::printf(
        "{\"frame_size\": \"%dx%d\", \"network_size\": \"%dx%d\", \"arch\": \"%s\", \"threads\": 1, "
        "\"kernels\": \"generic\", \"frames\": %d, \"extract_ms_median\": %.3f, \"extract_ms_p90\": %.3f, "
        "\"fps\": %.2f, \"keypoints\": %d, \"arena_bytes\": %zu, \"peak_rss_kb\": %ld, \"image\": \"%s\"}\n",
        g.frame_w, g.frame_h, g.net_w, g.net_h, arch_name(), frames, median, p90, 1000.0 / median, features.count,
        g.arena_bytes, usage.ru_maxrss, source.c_str());
  } else {
    std::printf("xfeat bench: %s, %dx%d frame (network %dx%d), %s, 1 thread, generic kernels\n", source.c_str(),
                g.frame_w, g.frame_h, g.net_w, g.net_h, arch_name());
    std::printf("  extract: median %.2f ms, p90 %.2f ms over %d frames (%.1f FPS), %d keypoints\n", median, p90,
                frames, 1000.0 / median, features.count);
    std::printf("  arena %zu bytes, peak RSS %ld kB\n", g.arena_bytes, usage.ru_maxrss);
  }
  return 0;
}

}  // namespace xfeat::cli
