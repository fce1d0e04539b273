// `xfeat extract IMAGE`: sparse XFeat features of one image.
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command_line.h"
#include "cli/commands.h"
#include "cli/image_frame.h"
#include "platform/io/npy.h"
#include "xfeat/extractor.h"
#include "xfeat_model.h"

namespace xfeat::cli {
namespace {

constexpr char kHelp[] =
    "usage: xfeat extract IMAGE [--top-k N] [--threshold T] [--out DIR]\n"
    "\n"
    "Detects XFeat keypoints and computes their 64-d descriptors. IMAGE is PGM, PNG or JPEG; colour is\n"
    "converted to grey and images of another size are area-resized to the graph's frame size.\n"
    "Keypoints are reported in IMAGE's pixel coordinates, sorted by score.\n"
    "\n"
    "  --top-k N       keypoints to keep (default and maximum: the build's capacity)\n"
    "  --threshold T   heatmap probability a keypoint must exceed (default 0.05)\n"
    "  --out DIR       write keypoints.npy [N,2], scores.npy [N], descriptors.npy [N,64] (float32);\n"
    "                  DIR is created if missing. Without --out a summary is printed.\n";

Status make_dir(const std::string& dir) {
  struct stat st;
  if (::stat(dir.c_str(), &st) == 0)
    return S_ISDIR(st.st_mode) ? Status::ok() : Status::error("%s exists and is not a directory", dir.c_str());
  if (::mkdir(dir.c_str(), 0755) != 0) return Status::error("cannot create directory %s", dir.c_str());
  return Status::ok();
}

// All three arrays are written under temporary names first, so a failure leaves no partial set.
Status write_features(const std::string& dir, const Features& f) {
  Status s = make_dir(dir);
  if (!s) return s;
  const int64_t n = f.count;
  const std::string names[3] = {"keypoints.npy", "scores.npy", "descriptors.npy"};
  s = io::write_npy(dir + "/" + names[0] + ".tmp", f.xy.data(), {n, 2});
  if (s) s = io::write_npy(dir + "/" + names[1] + ".tmp", f.scores.data(), {n});
  if (s) s = io::write_npy(dir + "/" + names[2] + ".tmp", f.descriptors.data(), {n, kDescriptorDim});
  for (const auto& name : names) {
    const std::string tmp = dir + "/" + name + ".tmp";
    if (s && std::rename(tmp.c_str(), (dir + "/" + name).c_str()) != 0)
      s = Status::error("cannot write %s/%s", dir.c_str(), name.c_str());
    std::remove(tmp.c_str());
  }
  return s;
}

void print_summary(const std::string& path, const ImageFrame& img, const Extractor& ex, const Features& f,
                   double ms) {
  std::printf("%s: %dx%d image, %dx%d graph frame\n", path.c_str(), img.source_w, img.source_h, ex.frame_width(),
              ex.frame_height());
  std::printf("  %d keypoints (top-k %d, threshold %.3g) in %.1f ms\n", f.count, ex.options().top_k,
              ex.options().detection_threshold, ms);
  if (f.count == 0) return;
  std::vector<float> scores(f.scores.begin(), f.scores.begin() + f.count);
  std::sort(scores.begin(), scores.end());
  std::printf("  score: max %.4f, median %.4f, min %.4f\n", scores.back(), scores[scores.size() / 2], scores.front());
  std::printf("  best keypoints (x, y, score):\n");
  for (int i = 0; i < std::min(f.count, 5); ++i)
    std::printf("    %8.2f %8.2f  %.4f\n", f.xy[2 * i], f.xy[2 * i + 1], f.scores[i]);
}

}  // namespace

int extract_command(int argc, char** argv) {
  CommandLine cl;
  Status s = cl.parse(argc, argv, {{"--top-k", true}, {"--threshold", true}, {"--out", true}, {"--help", false}});
  if (s && cl.has("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  ExtractorOptions options;
  if (s) s = cl.get_int("--top-k", kDefaultTopK, 1, kDefaultTopK, &options.top_k);
  if (s) s = cl.get_float("--threshold", 0.05f, 0.0f, 1.0f, &options.detection_threshold);
  if (s && cl.positionals().size() != 1) s = Status::error("extract takes one IMAGE (see --help)");
  if (!s) return fail("extract", s);

  const std::string path = cl.positionals()[0];
  Extractor extractor(model::default_graph(), options);
  ImageFrame img;
  s = load_image_frame(path, extractor.frame_width(), extractor.frame_height(), &img);
  Features features;
  const auto t0 = std::chrono::steady_clock::now();
  if (s) s = extractor.extract(image::view_of(img.frame), features);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!s) return fail("extract", s);

  for (int i = 0; i < features.count; ++i) {
    features.xy[2 * i] *= img.to_source_x;
    features.xy[2 * i + 1] *= img.to_source_y;
  }
  if (cl.has("--out")) {
    s = write_features(cl.get("--out"), features);
    if (!s) return fail("extract", s);
    std::printf("%s: %d keypoints -> %s\n", path.c_str(), features.count, cl.get("--out").c_str());
  } else {
    print_summary(path, img, extractor, features, ms);
  }
  return 0;
}

}  // namespace xfeat::cli
