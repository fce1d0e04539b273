// MnnMatcher semantics on hand-made descriptors: the blocked computation against a plain full
// matrix, min_cossim (strictly greater, ignored when <= 0), first index on ties (also across
// tile boundaries), empty and single-descriptor inputs, argument errors, and the same matches at
// every thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "xfeat/mnn_matcher.h"
#include "runtime/threads/thread_pool.h"
#include "tests/match/random_descriptors.h"

namespace xfeat {
namespace {

constexpr int kCapacity = 512;

// The reference algorithm on the full matrix, as XFeatReference.mnn.
std::vector<Match> naive_mnn(const std::vector<float>& d0, int n0, const std::vector<float>& d1, int n1,
                             float min_cossim) {
  std::vector<float> sim(static_cast<size_t>(n0) * n1);
  for (int i = 0; i < n0; ++i)
    for (int j = 0; j < n1; ++j) {
      float s = 0.0f;
      for (int k = 0; k < kDescriptorDim; ++k) s += d0[i * kDescriptorDim + k] * d1[j * kDescriptorDim + k];
      sim[i * n1 + j] = s;
    }
  std::vector<int> m10(n1, 0);
  for (int j = 0; j < n1; ++j)
    for (int i = 1; i < n0; ++i)
      if (sim[i * n1 + j] > sim[m10[j] * n1 + j]) m10[j] = i;
  std::vector<Match> out;
  for (int i = 0; i < n0; ++i) {
    int m01 = 0;
    for (int j = 1; j < n1; ++j)
      if (sim[i * n1 + j] > sim[i * n1 + m01]) m01 = j;
    if (m10[m01] != i) continue;
    if (min_cossim > 0 && !(sim[i * n1 + m01] > min_cossim)) continue;
    out.push_back(Match{i, m01, sim[i * n1 + m01]});
  }
  return out;
}

// Descriptor rows given by a few non-zero entries (unit length is the caller's business).
std::vector<float> zeros(int n) { return std::vector<float>(static_cast<size_t>(n) * kDescriptorDim, 0.0f); }
void set(std::vector<float>* d, int row, int dim, float value) { (*d)[row * kDescriptorDim + dim] = value; }

TEST(MnnMatcher, BlockedEqualsFullMatrix) {
  MnnMatcher matcher(kCapacity);
  Matches out(kCapacity);
  // Sizes around the 64 x 64 tile: tails in both directions, and more rows than columns and back.
  const int sizes[][2] = {{1, 1}, {1, 200}, {200, 1}, {63, 64}, {64, 65}, {65, 64}, {130, 129}, {300, 250}, {250, 300}};
  for (const auto& size : sizes) {
    const int n0 = size[0], n1 = size[1];
    std::vector<float> d0 = testing::random_unit_descriptors(n0, 7 + n0);
    std::vector<float> d1 = testing::random_unit_descriptors(n1, 11 + n1);
    // Make most of d0 recognisable in d1, as for two views of a scene.
    for (int i = 0; i < std::min(n0, n1) / 2; ++i)
      for (int k = 0; k < kDescriptorDim; ++k) d1[(2 * i % n1) * kDescriptorDim + k] = 0.9f * d0[i * kDescriptorDim + k] + 0.1f * d1[(2 * i % n1) * kDescriptorDim + k];
    for (float min_cossim : {MnnMatcher::kNoMinCossim, 0.5f}) {
      ASSERT_TRUE(matcher.match(d0.data(), n0, d1.data(), n1, &out, min_cossim).is_ok());
      const std::vector<Match> expected = naive_mnn(d0, n0, d1, n1, min_cossim);
      ASSERT_EQ(out.count, static_cast<int>(expected.size())) << n0 << " x " << n1 << " min_cossim " << min_cossim;
      for (int k = 0; k < out.count; ++k) {
        EXPECT_EQ(out.pairs[k].i0, expected[k].i0) << n0 << " x " << n1 << " match " << k;
        EXPECT_EQ(out.pairs[k].i1, expected[k].i1) << n0 << " x " << n1 << " match " << k;
        EXPECT_NEAR(out.pairs[k].similarity, expected[k].similarity, 1e-6f);
      }
    }
  }
}

// d0[i] = e_i, d1[i] = c_i e_i + sqrt(1 - c_i^2) e_(32+i): sim[i][j] = c_i if i == j else 0.
TEST(MnnMatcher, MinCossimIsStrictAndOffByDefault) {
  const float c[] = {0.95f, 0.83f, 0.82f, 0.5f, 0.1f};
  const int n = 5;
  std::vector<float> d0 = zeros(n), d1 = zeros(n);
  for (int i = 0; i < n; ++i) {
    set(&d0, i, i, 1.0f);
    set(&d1, i, i, c[i]);
    set(&d1, i, 32 + i, std::sqrt(1.0f - c[i] * c[i]));
  }
  MnnMatcher matcher(8);
  Matches out(8);

  ASSERT_TRUE(matcher.match(d0.data(), n, d1.data(), n, &out).is_ok());
  ASSERT_EQ(out.count, n);  // default: no threshold
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(out.pairs[i].i0, i);
    EXPECT_EQ(out.pairs[i].i1, i);
    EXPECT_EQ(out.pairs[i].similarity, c[i]);
  }

  ASSERT_TRUE(matcher.match(d0.data(), n, d1.data(), n, &out, 0.82f).is_ok());
  ASSERT_EQ(out.count, 2);  // 0.82 itself is not > 0.82
  EXPECT_EQ(out.pairs[0].i0, 0);
  EXPECT_EQ(out.pairs[1].i0, 1);

  // The reference applies min_cossim only when > 0.
  for (float off : {0.0f, -0.5f, MnnMatcher::kNoMinCossim}) {
    ASSERT_TRUE(matcher.match(d0.data(), n, d1.data(), n, &out, off).is_ok());
    EXPECT_EQ(out.count, n) << "min_cossim " << off;
  }
}

TEST(MnnMatcher, TiesTakeTheFirstIndexAsTorchArgmax) {
  MnnMatcher matcher(kCapacity);
  Matches out(kCapacity);
  {  // One query, three identical candidates: m01 = 0.
    std::vector<float> d0 = zeros(1), d1 = zeros(3);
    set(&d0, 0, 0, 1.0f);
    for (int j = 0; j < 3; ++j) set(&d1, j, 0, 1.0f);
    ASSERT_TRUE(matcher.match(d0.data(), 1, d1.data(), 3, &out).is_ok());
    ASSERT_EQ(out.count, 1);
    EXPECT_EQ(out.pairs[0].i1, 0);
  }
  {  // Two identical queries for one candidate: m10 = 0, so only query 0 is mutual.
    std::vector<float> d0 = zeros(2), d1 = zeros(1);
    set(&d0, 0, 0, 1.0f);
    set(&d0, 1, 0, 1.0f);
    set(&d1, 0, 0, 1.0f);
    ASSERT_TRUE(matcher.match(d0.data(), 2, d1.data(), 1, &out).is_ok());
    ASSERT_EQ(out.count, 1);
    EXPECT_EQ(out.pairs[0].i0, 0);
  }
  {  // Ties in different tiles: columns 70 and 130 (row max), rows 65 and 129 (column max).
    const int n0 = 200, n1 = 200;
    std::vector<float> d0 = zeros(n0), d1 = zeros(n1);
    for (int i = 0; i < n0; ++i) set(&d0, i, 1, 1.0f);       // background: sim 0.5 with everything
    for (int j = 0; j < n1; ++j) set(&d1, j, 1, 0.5f);
    set(&d0, 0, 0, 1.0f);                                       // row 0 prefers columns with dim 0 ...
    set(&d1, 70, 0, 1.0f);
    set(&d1, 130, 0, 1.0f);
    set(&d1, 10, 2, 1.0f);                                      // ... column 10 prefers rows with dim 2
    set(&d0, 65, 2, 1.0f);
    set(&d0, 129, 2, 1.0f);
    ASSERT_TRUE(matcher.match(d0.data(), n0, d1.data(), n1, &out).is_ok());
    const std::vector<Match> expected = naive_mnn(d0, n0, d1, n1, MnnMatcher::kNoMinCossim);
    ASSERT_EQ(out.count, static_cast<int>(expected.size()));
    bool saw_row0 = false, saw_row65 = false;
    for (int k = 0; k < out.count; ++k) {
      EXPECT_EQ(out.pairs[k].i0, expected[k].i0);
      EXPECT_EQ(out.pairs[k].i1, expected[k].i1);
      if (out.pairs[k].i0 == 0) saw_row0 = out.pairs[k].i1 == 70;
      if (out.pairs[k].i0 == 65) saw_row65 = out.pairs[k].i1 == 10;
      EXPECT_NE(out.pairs[k].i0, 129);
      EXPECT_NE(out.pairs[k].i1, 130);
    }
    EXPECT_TRUE(saw_row0);
    EXPECT_TRUE(saw_row65);
  }
}

TEST(MnnMatcher, EmptyInputsGiveNoMatches) {
  MnnMatcher matcher(16);
  Matches out(16);
  out.count = 7;
  const std::vector<float> d = testing::random_unit_descriptors(4, 3);
  ASSERT_TRUE(matcher.match(d.data(), 0, d.data(), 4, &out).is_ok());
  EXPECT_EQ(out.count, 0);
  ASSERT_TRUE(matcher.match(d.data(), 4, d.data(), 0, &out).is_ok());
  EXPECT_EQ(out.count, 0);
  ASSERT_TRUE(matcher.match(nullptr, 0, nullptr, 0, &out).is_ok());
  EXPECT_EQ(out.count, 0);
  Features empty(16), some(16);
  some.count = 4;
  std::copy(d.begin(), d.end(), some.descriptors.begin());
  ASSERT_TRUE(matcher.match(empty, some, &out).is_ok());
  EXPECT_EQ(out.count, 0);
}

TEST(MnnMatcher, SingleDescriptorEitherSideAlwaysMatchesItsNearest) {
  MnnMatcher matcher(64);
  Matches out(64);
  const std::vector<float> one = testing::random_unit_descriptors(1, 5);
  const std::vector<float> many = testing::random_unit_descriptors(40, 6);
  int best = 0;
  float best_sim = -2.0f;
  for (int j = 0; j < 40; ++j) {
    float s = 0.0f;
    for (int k = 0; k < kDescriptorDim; ++k) s += one[k] * many[j * kDescriptorDim + k];
    if (s > best_sim) best_sim = s, best = j;
  }
  ASSERT_TRUE(matcher.match(one.data(), 1, many.data(), 40, &out).is_ok());
  ASSERT_EQ(out.count, 1);
  EXPECT_EQ(out.pairs[0].i0, 0);
  EXPECT_EQ(out.pairs[0].i1, best);
  ASSERT_TRUE(matcher.match(many.data(), 40, one.data(), 1, &out).is_ok());
  ASSERT_EQ(out.count, 1);
  EXPECT_EQ(out.pairs[0].i0, best);
  EXPECT_EQ(out.pairs[0].i1, 0);
  // 1 x 1 matches whatever the similarity (here negative), unless a threshold applies.
  std::vector<float> neg(one);
  for (float& v : neg) v = -v;
  ASSERT_TRUE(matcher.match(one.data(), 1, neg.data(), 1, &out).is_ok());
  ASSERT_EQ(out.count, 1);
  EXPECT_NEAR(out.pairs[0].similarity, -1.0f, 1e-6f);
  ASSERT_TRUE(matcher.match(one.data(), 1, neg.data(), 1, &out, 0.82f).is_ok());
  EXPECT_EQ(out.count, 0);
}

TEST(MnnMatcher, RejectsInputsBeyondCapacity) {
  MnnMatcher matcher(8);
  Matches out(8), small(2);
  const std::vector<float> d = testing::random_unit_descriptors(9, 1);
  EXPECT_FALSE(matcher.match(d.data(), 9, d.data(), 4, &out).is_ok());
  EXPECT_FALSE(matcher.match(d.data(), 4, d.data(), 9, &out).is_ok());
  EXPECT_FALSE(matcher.match(d.data(), -1, d.data(), 4, &out).is_ok());
  EXPECT_FALSE(matcher.match(d.data(), 4, d.data(), 4, &small).is_ok());
  EXPECT_FALSE(matcher.match(d.data(), 4, d.data(), 4, nullptr).is_ok());
  EXPECT_TRUE(matcher.match(d.data(), 2, d.data(), 8, &small).is_ok());  // at most min(n0, n1) pairs
}

// Rows split over a pool: the same matches, bit for bit, at every thread count, with ties
// across the parts' row boundaries (identical rows far apart) and columns (identical columns).
TEST(MnnMatcher, SameMatchesAtEveryThreadCount) {
  const int n0 = 301, n1 = 277;
  std::vector<float> d0 = testing::random_unit_descriptors(n0, 5), d1 = testing::random_unit_descriptors(n1, 6);
  for (int i = 0; i < n0 / 2; ++i)
    for (int k = 0; k < kDescriptorDim; ++k)
      d1[(i % n1) * kDescriptorDim + k] = 0.8f * d0[i * kDescriptorDim + k] + 0.2f * d1[(i % n1) * kDescriptorDim + k];
  for (int k = 0; k < kDescriptorDim; ++k) {
    d0[290 * kDescriptorDim + k] = d0[3 * kDescriptorDim + k];    // rows 3 and 290: one part and the last
    d0[150 * kDescriptorDim + k] = d0[149 * kDescriptorDim + k];
    d1[270 * kDescriptorDim + k] = d1[3 * kDescriptorDim + k];    // columns 3 and 270
  }
  MnnMatcher single(kCapacity);
  Matches expected(kCapacity);
  ASSERT_TRUE(single.match(d0.data(), n0, d1.data(), n1, &expected).is_ok());
  ASSERT_GT(expected.count, 50);
  const std::vector<Match> naive = naive_mnn(d0, n0, d1, n1, MnnMatcher::kNoMinCossim);
  ASSERT_EQ(expected.count, static_cast<int>(naive.size()));
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    MnnMatcher matcher(kCapacity, &pool);
    Matches out(kCapacity);
    for (int repeat = 0; repeat < 2; ++repeat) {  // the second call reuses the parts' scratch
      ASSERT_TRUE(matcher.match(d0.data(), n0, d1.data(), n1, &out).is_ok());
      ASSERT_EQ(out.count, expected.count) << threads << " threads";
      for (int k = 0; k < out.count; ++k) {
        EXPECT_EQ(out.pairs[k].i0, expected.pairs[k].i0) << threads << " threads, match " << k;
        EXPECT_EQ(out.pairs[k].i1, expected.pairs[k].i1) << threads << " threads, match " << k;
        EXPECT_EQ(out.pairs[k].similarity, expected.pairs[k].similarity) << threads << " threads, match " << k;
      }
    }
    // Fewer rows than parts: idle parts change nothing.
    ASSERT_TRUE(matcher.match(d0.data(), 3, d1.data(), n1, &out).is_ok());
    ASSERT_TRUE(single.match(d0.data(), 3, d1.data(), n1, &expected).is_ok());
    ASSERT_EQ(out.count, expected.count) << threads << " threads, 3 rows";
    ASSERT_TRUE(single.match(d0.data(), n0, d1.data(), n1, &expected).is_ok());
  }
}

}  // namespace
}  // namespace xfeat
