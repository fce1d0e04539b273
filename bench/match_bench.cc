#include "bench/match_bench.h"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include "bench/bench_frames.h"
#include "cli/commands.h"
#include "xfeat/mnn_matcher.h"

namespace xfeat::cli {
int match_bench(Extractor& extractor, const ImageFrame& frame0, const std::string& source,
                const std::string& partner_path, int frames, int warmup, bool json) {
  image::GrayImage partner;
  std::string partner_name;
  if (Status s = partner_frame(frame0.frame, partner_path, extractor.frame_width(), extractor.frame_height(),
                               &partner, &partner_name);
      !s)
    return fail("bench", s);
  Features f0, f1;
  Status s = extractor.extract(image::view_of(frame0.frame), f0);
  if (s) s = extractor.extract(image::view_of(partner), f1);
  if (!s) return fail("bench", s);

  MnnMatcher matcher(std::max(f0.capacity(), f1.capacity()), &extractor.pool());
  Matches matches(std::max(f0.capacity(), f1.capacity()));
  std::vector<double> ms;
  ms.reserve(static_cast<size_t>(frames));
  for (int i = 0; i < warmup + frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    s = matcher.match(f0, f1, &matches);
    const auto t1 = std::chrono::steady_clock::now();
    if (!s) return fail("bench", s);
    if (i >= warmup) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  const double median = percentile(ms, 0.5), p90 = percentile(ms, 0.9);
  if (json) {
    std::printf("{\"mode\": \"match\", \"threads\": %d, \"frames\": %d, \"warmup\": %d, \"match_ms_median\": %.3f, "
                "\"match_ms_p90\": %.3f, \"keypoints\": [%d, %d], \"matches\": %d, \"peak_rss_kb\": %ld, "
                "\"image\": \"%s\", \"partner\": \"%s\"}\n",
                extractor.threads(), frames, warmup, median, p90, f0.count, f1.count, matches.count, usage.ru_maxrss,
                source.c_str(), partner_name.c_str());
  } else {
    std::printf("xfeat bench --match-only: %s + %s, %d thread%s\n", source.c_str(), partner_name.c_str(),
                extractor.threads(), extractor.threads() == 1 ? "" : "s");
    std::printf("  MNN match of %d x %d keypoints: median %.3f ms, p90 %.3f ms over %d calls, %d matches; "
                "peak RSS %ld kB\n",
                f0.count, f1.count, median, p90, frames, matches.count, usage.ru_maxrss);
  }
  return 0;
}

}  // namespace xfeat::cli
