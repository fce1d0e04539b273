// SparseKeypointSelector on a small hand-made scene. Expected keypoints, scores and the first
// descriptor channels come from the reference's detect_and_compute steps (torch 1.13) run on
// the same maps.
#include "runtime/postprocess/sparse_keypoints.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "runtime/kernels/generic/kernels.h"
#include "runtime/threads/thread_pool.h"

namespace xfeat {
namespace {

constexpr int kW = 32, kH = 24;                       // network resolution
constexpr int kCellsW = kW / kCellSize, kCellsH = kH / kCellSize;
constexpr float kThreshold = 0.05f;
const float kScaleY = static_cast<float>(360.0 / 352.0);  // as the reference rounds rh

struct Peak {
  int x, y;
  float heat;
};

// Ties (0.5 at seven places where the reliability sample is exactly 1), a stronger peak later
// in row-major order, a plateau pair, a suppressed neighbour, keypoints on every border, one
// exactly at the threshold and one just above it.
constexpr Peak kPeaks[] = {
    {4, 4, 0.5f},    {10, 4, 0.5f},  {16, 4, 0.5f},  {22, 4, 0.5f},  {4, 7, 0.5f},
    {10, 7, 0.5f},   {16, 7, 0.5f},  {13, 5, 0.6f},  {26, 12, 0.3f}, {27, 12, 0.3f},
    {28, 13, 0.2f},  {31, 10, 0.4f}, {12, 23, 0.4f}, {0, 16, 0.35f}, {20, 0, 0.35f},
    {8, 18, 0.05f},  {6, 14, 0.05000001f},
};

struct Expected {
  float x, y, score;
  float descriptor_head[4];  // channels 0..3
};

constexpr Expected kExpected[] = {
    {13.0f, 5.11363602f, 0.600000024f, {0.0786691979f, -0.168764874f, 0.0771821663f, -0.0228421278f}},
    {4.0f, 4.090909f, 0.5f, {-0.19928816f, 0.0806009993f, -0.0770493671f, 0.195331126f}},
    {10.0f, 4.090909f, 0.5f, {-0.0676695928f, -0.151876286f, 0.115592562f, -0.010439123f}},
    {16.0f, 4.090909f, 0.5f, {0.243758097f, -0.0615531467f, -0.0370578729f, 0.12389867f}},
    {22.0f, 4.090909f, 0.5f, {0.190764099f, -0.0338674746f, -0.102651954f, 0.132599056f}},
    {4.0f, 7.159091f, 0.5f, {-0.218313307f, 0.192961544f, -0.0590657294f, 0.0992041752f}},
    {10.0f, 7.159091f, 0.5f, {0.0275198463f, -0.147268251f, -0.00747254677f, 0.0128128054f}},
    {16.0f, 7.159091f, 0.5f, {0.243690655f, 0.033952523f, -0.177278012f, 0.0490996428f}},
    {26.0f, 12.272727f, 0.300000012f, {0.0778010488f, -0.050716646f, 0.208052889f, 0.0285955667f}},
    {27.0f, 12.272727f, 0.300000012f, {0.0909909755f, -0.0672865734f, 0.190081745f, 0.0500450246f}},
    {20.0f, 0.0f, 0.174999997f, {0.203955412f, 0.00853681657f, -0.117310934f, 0.171698153f}},
    {0.0f, 16.363636f, 0.174999997f, {0.0198014714f, -0.0028789246f, 0.18200244f, -0.112310022f}},
    {6.0f, 14.318182f, 0.0500000082f, {-0.0202471185f, 0.15954572f, 0.0394326858f, -0.0912186056f}},
};
constexpr int kExpectedCount = sizeof kExpected / sizeof kExpected[0];

struct Scene {
  std::vector<float> heat = std::vector<float>(kW * kH, 0.0f);
  std::vector<float> reliability = std::vector<float>(kCellsW * kCellsH, 1.0f);
  std::vector<float> descriptors = std::vector<float>(kDescriptorDim * kCellsW * kCellsH);

  Scene() {
    for (const Peak& p : kPeaks) heat[p.y * kW + p.x] = p.heat;
    // Exactly representable values, so the test and the reference build the same map.
    for (int c = 0; c < kDescriptorDim; ++c)
      for (int y = 0; y < kCellsH; ++y)
        for (int x = 0; x < kCellsW; ++x)
          descriptors[(c * kCellsH + y) * kCellsW + x] =
              static_cast<float>((c * 7 + y * 3 + x * 5) % 11 - 5) / 4.0f;
    kernels::f32_l2norm_channels__generic(kDescriptorDim, kCellsW * kCellsH, descriptors.data(),
                                          descriptors.data(), 0, kCellsW * kCellsH);
  }
  SparseMaps maps() const { return {heat.data(), reliability.data(), descriptors.data(), kW, kH}; }
};

struct Output {
  std::vector<float> xy, scores, descriptors;
  int count = 0;
  explicit Output(int capacity)
      : xy(2 * capacity), scores(capacity), descriptors(kDescriptorDim * capacity) {}
};

Output run(SparseKeypointSelector& selector, const SparseMaps& maps, int top_k) {
  Output out(selector.capacity());
  out.count = selector.select(maps, kThreshold, top_k, 1.0f, kScaleY, out.xy.data(),
                              out.scores.data(), out.descriptors.data());
  return out;
}

void expect_matches_reference(const Output& out, int count) {
  ASSERT_EQ(out.count, count);
  for (int k = 0; k < count; ++k) {
    const Expected& e = kExpected[k];
    EXPECT_EQ(out.xy[2 * k], e.x) << "keypoint " << k;
    EXPECT_EQ(out.xy[2 * k + 1], e.y) << "keypoint " << k;
    EXPECT_EQ(out.scores[k], e.score) << "keypoint " << k;
    const float* d = &out.descriptors[k * kDescriptorDim];
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(d[c], e.descriptor_head[c], 1e-6f) << "keypoint " << k;
    double norm_sq = 0.0;
    for (int c = 0; c < kDescriptorDim; ++c) norm_sq += double(d[c]) * d[c];
    EXPECT_NEAR(norm_sq, 1.0, 1e-5) << "keypoint " << k;
  }
}

TEST(SparseKeypointSelector, MatchesReferenceOnHandMadeScene) {
  // Ties resolve in row-major candidate order; (31, 10) and (12, 23) lie on the last column and
  // row, sample the zero padding, score 0 and are dropped; (0, 16) and (20, 0) are kept; the
  // plateau pair both survive; (28, 13) and (8, 18) are not candidates.
  Scene scene;
  SparseKeypointSelector selector(kW, kH, 64);
  const Output out = run(selector, scene.maps(), 100);
  expect_matches_reference(out, kExpectedCount);
  EXPECT_EQ(selector.dropped_candidates(), 0);
}

TEST(SparseKeypointSelector, SharedWithAPoolGivesTheSameKeypoints) {
  // Three threads, one band (cell row) each; the descriptors in ranges of keypoints.
  Scene scene;
  ThreadPool pool(3);
  SparseKeypointSelector selector(kW, kH, 64, &pool);
  expect_matches_reference(run(selector, scene.maps(), 100), kExpectedCount);
  // A plateau overflows every band's share: the one-scan path, the same as without a pool.
  for (float& v : scene.heat) v = 0.5f;
  SparseKeypointSelector alone(kW, kH, 4096), shared(kW, kH, 4096, &pool);
  const Output a = run(alone, scene.maps(), 4096), b = run(shared, scene.maps(), 4096);
  ASSERT_EQ(a.count, b.count);
  EXPECT_EQ(a.xy, b.xy);
  EXPECT_EQ(a.scores, b.scores);
  EXPECT_EQ(a.descriptors, b.descriptors);
  EXPECT_EQ(alone.dropped_candidates(), shared.dropped_candidates());
}

TEST(SparseKeypointSelector, TopKTruncatesInsideATieInCandidateOrder) {
  Scene scene;
  SparseKeypointSelector selector(kW, kH, 64);
  expect_matches_reference(run(selector, scene.maps(), 4), 4);
}

TEST(SparseKeypointSelector, CapacityBoundsTheOutputLikeTopK) {
  Scene scene;
  SparseKeypointSelector selector(kW, kH, 3);
  EXPECT_EQ(selector.capacity(), 3);
  expect_matches_reference(run(selector, scene.maps(), 4096), 3);
}

TEST(SparseKeypointSelector, ScalesPositionsToTheFrame) {
  Scene scene;
  SparseKeypointSelector selector(kW, kH, 64);
  Output out(64);
  ASSERT_EQ(selector.select(scene.maps(), kThreshold, 1, 2.0f, 0.5f, out.xy.data(),
                            out.scores.data(), out.descriptors.data()),
            1);
  EXPECT_EQ(out.xy[0], 26.0f);
  EXPECT_EQ(out.xy[1], 2.5f);
}

TEST(SparseKeypointSelector, CountsCandidatesBeyondTheScratch) {
  // Not a softmax: a plateau over the whole map makes every pixel a peak, more than the
  // 20 per cell the scratch holds. The first ones in row-major order are used.
  Scene scene;
  for (float& v : scene.heat) v = 0.5f;
  SparseKeypointSelector selector(kW, kH, 4096);
  const Output out = run(selector, scene.maps(), 4096);
  const int cells = kCellsW * kCellsH;
  EXPECT_EQ(selector.dropped_candidates(), kW * kH - 20 * cells);
  EXPECT_GT(out.count, 0);
  EXPECT_LE(out.count, 20 * cells);
  // 12 bytes per candidate, the descriptor map interleaved (64 floats per cell) and a count per
  // band (cell row).
  EXPECT_EQ(selector.scratch_bytes(),
            static_cast<size_t>(20 * cells) * 12 + static_cast<size_t>(cells) * 64 * 4 + kCellsH * 4);
}

TEST(SparseKeypointSelector, RejectsMapsOfAnotherSize) {
#ifndef NDEBUG
  GTEST_SKIP() << "select() asserts on this in debug builds";
#endif
  Scene scene;
  SparseKeypointSelector selector(kW, kH, 64);
  SparseMaps maps = scene.maps();
  maps.net_w = kW + 8;
  Output out(64);
  EXPECT_EQ(selector.select(maps, kThreshold, 100, 1.0f, 1.0f, out.xy.data(), out.scores.data(),
                            out.descriptors.data()),
            0);
}

TEST(SparseKeypointSelector, EmptyHeatmapGivesNoKeypoints) {
  Scene scene;
  for (float& v : scene.heat) v = 0.01f;
  SparseKeypointSelector selector(kW, kH, 64);
  EXPECT_EQ(run(selector, scene.maps(), 100).count, 0);
}

}  // namespace
}  // namespace xfeat
