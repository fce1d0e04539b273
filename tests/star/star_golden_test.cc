// XFeat* end to end against the reference's match_star on the three golden pairs
// (golden/A__B/star_matches.npy, [M,4] x0 y0 x1 y1): at least 99% of the reference matches found
// within 0.01 px at both ends, at most 1% extra. Also: the second frame's coarse positions are
// bit-identical to the reference's (they are not refined, so every golden x1, y1 is one of ours).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "platform/io/image_file.h"
#include "platform/io/npy.h"
#include "runtime/star/dense_extractor.h"
#include "runtime/star/star_matcher.h"
#include "tests/support/shared_data.h"
#include "xfeat_model.h"

namespace xfeat {
namespace {

constexpr double kEndTolerancePx = 0.01;  // per end, Euclidean
constexpr double kFoundFraction = 0.99;   // of the reference matches
constexpr double kExtraFraction = 0.01;   // of the reference matches

struct GoldenPair {
  const char* a;
  const char* b;
};

bool within(const float* ref, const StarMatch& m) {
  return std::hypot(double(ref[0]) - m.x0, double(ref[1]) - m.y0) <= kEndTolerancePx &&
         std::hypot(double(ref[2]) - m.x1, double(ref[3]) - m.y1) <= kEndTolerancePx;
}

uint64_t bits_of(float x, float y) {
  uint32_t bx, by;
  std::memcpy(&bx, &x, 4);
  std::memcpy(&by, &y, 4);
  return (uint64_t{bx} << 32) | by;
}

class StarGolden : public ::testing::TestWithParam<GoldenPair> {};

TEST_P(StarGolden, MatchesReferenceMatchStar) {
  const std::string a = GetParam().a, b = GetParam().b;
  XFEAT_REQUIRE_SHARED(a_path, "golden/" + a + ".pgm");
  XFEAT_REQUIRE_SHARED(b_path, "golden/" + b + ".pgm");
  XFEAT_REQUIRE_SHARED(golden_path, "golden/" + a + "__" + b + "/star_matches.npy");
  image::GrayImage img_a, img_b;
  ASSERT_TRUE(io::read_gray_image(a_path, &img_a).is_ok());
  ASSERT_TRUE(io::read_gray_image(b_path, &img_b).is_ok());
  io::NpyArray golden;
  ASSERT_TRUE(io::read_npy(golden_path, &golden).is_ok());
  ASSERT_EQ(golden.shape.size(), 2u);
  ASSERT_EQ(golden.shape[1], 4);
  ASSERT_TRUE(golden.is_float);
  const int n_ref = static_cast<int>(golden.shape[0]);

  const StarModelDesc model = model::default_star_model();
  DenseExtractor extractor(model);
  StarMatcher matcher(*model.fine_matcher, extractor.capacity(), &extractor.pool());
  DenseFeatures pa(extractor.capacity()), pb(extractor.capacity());
  StarMatches matches(extractor.capacity());
  Status s = extractor.extract(image::view_of(img_a), &pa);
  if (s) s = extractor.extract(image::view_of(img_b), &pb);
  if (s) s = matcher.match(pa, pb, &matches);
  ASSERT_TRUE(s.is_ok()) << s.message();

  // Coarse positions of B, bit for bit.
  std::set<uint64_t> b_points;
  for (int i = 0; i < pb.count; ++i) b_points.insert(bits_of(pb.xy[2 * i], pb.xy[2 * i + 1]));
  int exact_coarse = 0;
  for (int r = 0; r < n_ref; ++r)
    exact_coarse += static_cast<int>(b_points.count(bits_of(golden.f32[4 * r + 2], golden.f32[4 * r + 3])));

  // Both ways within the tolerance (brute force: a few thousand squared is small).
  std::vector<bool> ours_used(matches.count, false);
  int found = 0;
  double worst = 0.0;
  for (int r = 0; r < n_ref; ++r) {
    const float* ref = &golden.f32[4 * r];
    for (int m = 0; m < matches.count; ++m) {
      if (!within(ref, matches.pairs[m])) continue;
      ++found;
      ours_used[m] = true;
      const StarMatch& p = matches.pairs[m];
      worst = std::max({worst, std::hypot(double(ref[0]) - p.x0, double(ref[1]) - p.y0),
                        std::hypot(double(ref[2]) - p.x1, double(ref[3]) - p.y1)});
      break;
    }
  }
  int extra = 0;
  for (int m = 0; m < matches.count; ++m) {
    if (ours_used[m]) continue;
    bool near_any = false;
    for (int r = 0; r < n_ref && !near_any; ++r) near_any = within(&golden.f32[4 * r], matches.pairs[m]);
    extra += near_any ? 0 : 1;
  }
  std::printf("star golden %s__%s: points %d + %d, mutual %d, reference %d matches, ours %d, found %d (%.2f%%) "
              "within %.2g px (worst %.2e px), extra %d (%.2f%%), coarse B positions bit-exact %d/%d\n",
              a.c_str(), b.c_str(), pa.count, pb.count, matcher.coarse_matches(), n_ref, matches.count, found,
              100.0 * found / std::max(n_ref, 1), kEndTolerancePx, worst, extra, 100.0 * extra / std::max(n_ref, 1),
              exact_coarse, n_ref);
  EXPECT_GE(found, kFoundFraction * n_ref);
  EXPECT_LE(extra, kExtraFraction * n_ref);
  EXPECT_GE(exact_coarse, kFoundFraction * n_ref);
  for (int m = 0; m < matches.count; ++m) EXPECT_GT(matches.pairs[m].confidence, 0.25f);
}

INSTANTIATE_TEST_SUITE_P(GoldenPairs, StarGolden,
                         ::testing::Values(GoldenPair{"graffiti_1", "graffiti_2"}, GoldenPair{"tum_00", "tum_05"},
                                           GoldenPair{"scannet_a", "scannet_b"}),
                         [](const ::testing::TestParamInfo<GoldenPair>& param_info) {
                           return std::string(param_info.param.a) + "__" + param_info.param.b;
                         });

}  // namespace
}  // namespace xfeat
