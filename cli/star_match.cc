#include "cli/star_match.h"

#include <cstdio>

#include "cli/commands.h"
#include "cli/image_frame.h"
#include "runtime/star/dense_extractor.h"
#include "runtime/star/star_matcher.h"
#include "xfeat_model.h"

namespace xfeat::cli {

int star_match_images(const std::string& path0, const std::string& path1, const io::ImageLimits& limits,
                      bool json) {
  const StarModelDesc model = model::default_star_model();
  DenseExtractor extractor(model);
  StarMatcher matcher(*model.fine_matcher, extractor.capacity(), &extractor.pool());
  DenseFeatures points0(extractor.capacity()), points1(extractor.capacity());
  StarMatches matches(extractor.capacity());
  ImageFrame image0, image1;
  Status s = load_image_frame(path0, extractor.frame_width(), extractor.frame_height(), &image0, limits);
  if (s) s = load_image_frame(path1, extractor.frame_width(), extractor.frame_height(), &image1, limits);
  if (s) s = extractor.extract(image::view_of(image0.frame), &points0);
  if (s) s = extractor.extract(image::view_of(image1.frame), &points1);
  if (s) s = matcher.match(points0, points1, &matches);
  if (!s) return fail("match", s);

  if (json) std::printf("{\"count\": %d, \"matches\": [", matches.count);
  for (int m = 0; m < matches.count; ++m) {
    const StarMatch& p = matches.pairs[m];
    const float x0 = p.x0 * image0.to_source_x, y0 = p.y0 * image0.to_source_y;
    const float x1 = p.x1 * image1.to_source_x, y1 = p.y1 * image1.to_source_y;
    if (json)
      std::printf("%s[%.3f, %.3f, %.3f, %.3f]", m ? ", " : "", x0, y0, x1, y1);
    else
      std::printf("%.3f %.3f %.3f %.3f\n", x0, y0, x1, y1);
  }
  if (json) std::printf("]}\n");
  return 0;
}

}  // namespace xfeat::cli
