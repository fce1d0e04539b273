// `xfeat match IMG1 IMG2`: sparse XFeat matches between two images (mutual nearest neighbours).
#include <cstdio>
#include <string>

#include "cli/command_line.h"
#include "cli/commands.h"
#include "cli/image_frame.h"
#include "cli/star_match.h"
#include "xfeat/extractor.h"
#include "xfeat/mnn_matcher.h"
#include "xfeat_model.h"

namespace xfeat::cli {
namespace {

constexpr char kHelp[] =
    "usage: xfeat match IMG1 IMG2 [--top-k N] [--min-cossim C] [--star] [--format txt|json]\n"
    "\n"
    "Extracts XFeat features from both images and matches them by mutual nearest neighbours on\n"
    "cosine similarity (the published match_xfeat). Each match is printed as `x0 y0 x1 y1`, in\n"
    "each input image's own pixel coordinates.\n"
    "\n"
    "  --top-k N        keypoints per image (default and maximum: the build's capacity)\n"
    "  --min-cossim C   also require similarity above C (default: none; the real-time demo uses 0.82)\n"
    "  --star           semi-dense XFeat* instead (match_star: scales 0.6 and 1.3, top-k 10000, refined\n"
    "                   matches of confidence > 0.25); --top-k and --min-cossim do not apply\n"
    "  --format F       txt (default): one match per line; json: {\"matches\": [[x0,y0,x1,y1], ...]}\n";

struct ImageFeatures {
  ImageFrame image;
  Features features;
};

Status extract_image(Extractor& extractor, const std::string& path, ImageFeatures* out) {
  Status s = load_image_frame(path, extractor.frame_width(), extractor.frame_height(), &out->image);
  if (s) s = extractor.extract(image::view_of(out->image.frame), out->features);
  return s;
}

}  // namespace

int match_command(int argc, char** argv) {
  CommandLine cl;
  Status s = cl.parse(argc, argv, {{"--top-k", true}, {"--min-cossim", true}, {"--format", true}, {"--star", false},
                                   {"--help", false}});
  if (s && cl.has("--help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  ExtractorOptions options;
  float min_cossim = MnnMatcher::kNoMinCossim;
  if (s) s = cl.get_int("--top-k", kDefaultTopK, 1, kDefaultTopK, &options.top_k);
  if (s) s = cl.get_float("--min-cossim", MnnMatcher::kNoMinCossim, -1.0f, 1.0f, &min_cossim);
  const std::string format = cl.get("--format", "txt");
  if (s && format != "txt" && format != "json") s = Status::error("--format takes txt or json, got '%s'", format.c_str());
  if (s && cl.positionals().size() != 2) s = Status::error("match takes two images IMG1 IMG2 (see --help)");
  if (s && cl.has("--star") && (cl.has("--top-k") || cl.has("--min-cossim")))
    s = Status::error("--star takes neither --top-k nor --min-cossim");
  if (!s) return fail("match", s);
  if (cl.has("--star")) return star_match_images(cl.positionals()[0], cl.positionals()[1], format == "json");

  Extractor extractor(model::default_graph(), options);
  ImageFeatures a, b;
  s = extract_image(extractor, cl.positionals()[0], &a);
  if (s) s = extract_image(extractor, cl.positionals()[1], &b);
  MnnMatcher matcher;
  Matches matches;
  if (s) s = matcher.match(a.features, b.features, &matches, min_cossim);
  if (!s) return fail("match", s);

  const bool json = format == "json";
  if (json) std::printf("{\"count\": %d, \"matches\": [", matches.count);
  for (int m = 0; m < matches.count; ++m) {
    const Match& p = matches.pairs[m];
    const float x0 = a.features.xy[2 * p.i0] * a.image.to_source_x, y0 = a.features.xy[2 * p.i0 + 1] * a.image.to_source_y;
    const float x1 = b.features.xy[2 * p.i1] * b.image.to_source_x, y1 = b.features.xy[2 * p.i1 + 1] * b.image.to_source_y;
    if (json)
      std::printf("%s[%.3f, %.3f, %.3f, %.3f]", m ? ", " : "", x0, y0, x1, y1);
    else
      std::printf("%.3f %.3f %.3f %.3f\n", x0, y0, x1, y1);
  }
  if (json) std::printf("]}\n");
  return 0;
}

}  // namespace xfeat::cli
