#include "bench/star_bench.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "bench/bench_frames.h"
#include "cli/commands.h"
#include "runtime/star/dense_extractor.h"
#include "runtime/star/star_matcher.h"
#include "xfeat_model.h"

namespace xfeat::cli {
namespace {

double ms_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

int star_bench(const ImageFrame& frame0, const std::string& source, const std::string& partner_path, int pairs,
               int warmup, bool json) {
  const StarModelDesc model = model::default_star_model();
  DenseExtractor extractor(model, kStarTopK, /*threads=*/1);  // single thread, as `xfeat bench`
  StarMatcher matcher(*model.fine_matcher, extractor.capacity(), &extractor.pool());
  DenseFeatures points0(extractor.capacity()), points1(extractor.capacity());
  StarMatches matches(extractor.capacity());

  image::GrayImage partner;
  std::string partner_name;
  if (Status s = partner_frame(frame0.frame, partner_path, extractor.frame_width(), extractor.frame_height(),
                               &partner, &partner_name);
      !s)
    return fail("bench", s);

  std::vector<double> pair_ms, extract_ms, match_ms;
  for (int i = 0; i < warmup + pairs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    Status s = extractor.extract(image::view_of(frame0.frame), &points0);
    const auto t1 = std::chrono::steady_clock::now();
    if (s) s = extractor.extract(image::view_of(partner), &points1);
    const auto t2 = std::chrono::steady_clock::now();
    if (s) s = matcher.match(points0, points1, &matches);
    const auto t3 = std::chrono::steady_clock::now();
    if (!s) return fail("bench", s);
    if (i < warmup) continue;
    pair_ms.push_back(ms_between(t0, t3));
    extract_ms.push_back(ms_between(t0, t1));
    extract_ms.push_back(ms_between(t1, t2));
    match_ms.push_back(ms_between(t2, t3));
  }
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  const DenseGraphDesc& lo = extractor.graph(0);
  const DenseGraphDesc& hi = extractor.graph(1);
  if (json) {
    std::printf(
        "{\"mode\": \"star\", \"frame_size\": \"%dx%d\", \"network_sizes\": [\"%dx%d\", \"%dx%d\"], \"threads\": 1, "
        "\"kernels\": \"%s\", \"pairs\": %d, \"pair_ms_median\": %.3f, \"pair_ms_p90\": %.3f, "
        "\"extract_ms_median\": %.3f, \"match_ms_median\": %.3f, \"points\": [%d, %d], \"coarse_matches\": %d, "
        "\"matches\": %d, \"arena_bytes\": %zu, \"peak_rss_kb\": %ld, \"image\": \"%s\", \"partner\": \"%s\"}\n",
        lo.frame_w, lo.frame_h, lo.net_w, lo.net_h, hi.net_w, hi.net_h, lo.isa, pairs, percentile(pair_ms, 0.5), percentile(pair_ms, 0.9),
        percentile(extract_ms, 0.5), percentile(match_ms, 0.5), points0.count, points1.count, matcher.coarse_matches(), matches.count,
        extractor.arena_bytes(), usage.ru_maxrss, source.c_str(), partner_name.c_str());
  } else {
    std::printf("xfeat bench --star: %s + %s, %dx%d frames (networks %dx%d and %dx%d), 1 thread, %s kernels\n",
                source.c_str(), partner_name.c_str(), lo.frame_w, lo.frame_h, lo.net_w, lo.net_h, hi.net_w, hi.net_h,
                lo.isa);
    std::printf("  pair: median %.2f ms, p90 %.2f ms over %d pairs (%.2f pairs/s)\n", percentile(pair_ms, 0.5), percentile(pair_ms, 0.9),
                pairs, 1000.0 / percentile(pair_ms, 0.5));
    std::printf("  dense extraction per frame: median %.2f ms; match (MNN + refinement): median %.2f ms\n",
                percentile(extract_ms, 0.5), percentile(match_ms, 0.5));
    std::printf("  %d + %d points, %d mutual, %d refined matches; arena %zu bytes, peak RSS %ld kB\n", points0.count,
                points1.count, matcher.coarse_matches(), matches.count, extractor.arena_bytes(), usage.ru_maxrss);
  }
  return 0;
}

}  // namespace xfeat::cli
