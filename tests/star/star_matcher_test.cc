// StarMatcher's refinement arithmetic with a stand-in MLP whose logits are chosen per match:
// confidence = max softmax(3 * logits), offset = expected (x - 4, y - 4) over the 8x8 grid,
// x0 = corner + offset / scale, and the confidence threshold; plus its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "runtime/star/star_matcher.h"
#include "tests/star/stand_in_fine_matcher.h"

namespace xfeat {
namespace {

constexpr int kPoints = 6;

// Point i's descriptor is e_i (dims 0..5), so MNN pairs i with i. The target cell of match i is
// kTarget[i]; the last point's logits are all equal (uniform: below any useful confidence).
constexpr int kTarget[kPoints] = {0, 9, 27, 36, 63, -1};
constexpr float kPeakLogit = 4.0f;

void fake_mlp(int rows, const float* in, float*, float*, float* out, ThreadPool&) {
  for (int r = 0; r < rows; ++r) {
    const float* row = in + r * 128;
    int point = 0;
    for (int d = 0; d < kPoints; ++d)
      if (row[d] > 0.5f) point = d;
    for (int k = 0; k < 64; ++k) out[r * 64 + k] = (k == kTarget[point]) ? kPeakLogit : 0.0f;
  }
}

FineMatcherDesc fake_desc() { return testing::stand_in_fine_matcher(fake_mlp); }

DenseFeatures points(float x_offset, float inv_scale) {
  DenseFeatures f(kPoints);
  f.count = kPoints;
  for (int i = 0; i < kPoints; ++i) {
    f.xy[2 * i] = 10.0f * i + x_offset;
    f.xy[2 * i + 1] = 5.0f * i;
    f.inv_scale[i] = inv_scale;
    for (int d = 0; d < 64; ++d) f.descriptors[i * 64 + d] = d == i ? 1.0f : 0.0f;
  }
  return f;
}

TEST(StarMatcher, RefinesByExpectedOffsetAndFiltersByConfidence) {
  const FineMatcherDesc desc = fake_desc();
  StarMatcher matcher(desc, kPoints);
  const DenseFeatures a = points(0.0f, 2.0f), b = points(100.0f, 0.5f);
  StarMatches out(kPoints);
  ASSERT_TRUE(matcher.match(a, b, &out).is_ok());
  EXPECT_EQ(matcher.coarse_matches(), kPoints);
  ASSERT_EQ(out.count, kPoints - 1);  // the uniform one has confidence 1/64
  // One logit 4 above 63 zeros: p = e^12 / (e^12 + 63).
  const double peak = std::exp(3.0 * kPeakLogit);
  const double p_peak = peak / (peak + 63.0), p_rest = 1.0 / (peak + 63.0);
  // The float sum of 1 + 63 * e^-12 drifts by ~60 half-ulps of 1 (torch's sums drift likewise, in
  // another order): confidences agree to 1e-5, offsets (times the scale 2) to 1e-4 px.
  for (int m = 0; m < out.count; ++m) {
    const int i = m;  // ascending first-frame index
    // The expected offset over all 64 cells.
    double ex = 0.0, ey = 0.0;
    for (int k = 0; k < 64; ++k) {
      const double p = k == kTarget[i] ? p_peak : p_rest;
      ex += p * (k % 8 - 4);
      ey += p * (k / 8 - 4);
    }
    EXPECT_NEAR(out.pairs[m].confidence, p_peak, 1e-5);
    EXPECT_NEAR(out.pairs[m].x0, a.xy[2 * i] + ex * 2.0, 1e-4) << "match " << m << " target " << kTarget[i];
    EXPECT_NEAR(out.pairs[m].y0, a.xy[2 * i + 1] + ey * 2.0, 1e-4) << "match " << m;
    EXPECT_EQ(out.pairs[m].x1, b.xy[2 * i]);  // the second frame is not refined
    EXPECT_EQ(out.pairs[m].y1, b.xy[2 * i + 1]);
  }
}

TEST(StarMatcher, Errors) {
  FineMatcherDesc missing = fake_desc();
  missing.available = false;
  const DenseFeatures a = points(0.0f, 1.0f);
  StarMatches out(kPoints);
  EXPECT_FALSE(StarMatcher(missing, kPoints).match(a, a, &out).is_ok());
  const FineMatcherDesc desc = fake_desc();
  StarMatcher matcher(desc, kPoints);
  StarMatches small(kPoints - 1);
  EXPECT_FALSE(matcher.match(a, a, &small).is_ok());
  EXPECT_FALSE(matcher.match(a, a, nullptr).is_ok());
  StarMatcher tiny(desc, kPoints - 1);  // below the point count: MNN's capacity error
  EXPECT_FALSE(tiny.match(a, a, &out).is_ok());
  DenseFeatures none(kPoints);
  ASSERT_TRUE(matcher.match(a, none, &out).is_ok());
  EXPECT_EQ(out.count, 0);
}

}  // namespace
}  // namespace xfeat
