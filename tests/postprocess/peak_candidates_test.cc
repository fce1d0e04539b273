// 5x5 NMS on small hand-made heatmaps.
#include "runtime/postprocess/peak_candidates.h"

#include <gtest/gtest.h>

#include <vector>

namespace xfeat {
namespace {

constexpr int kW = 16, kH = 12;
constexpr float kThreshold = 0.05f;

struct Heat {
  std::vector<float> v = std::vector<float>(kW * kH, 0.0f);
  void set(int x, int y, float value) { v[y * kW + x] = value; }
};

std::vector<int> candidates(const Heat& heat, int capacity = kW * kH,
                            PeakCandidates* counts = nullptr) {
  std::vector<int> pixels(capacity > 0 ? capacity : 1);
  const PeakCandidates found =
      find_peak_candidates(heat.v.data(), kW, kH, kThreshold, 0, kH, pixels.data(), capacity);
  if (counts) *counts = found;
  pixels.resize(found.stored);
  return pixels;
}

int at(int x, int y) { return y * kW + x; }

TEST(PeakCandidates, EqualNeighboursAreBothPeaks) {
  // max_pool2d's peak equals both plateau pixels, so heat == peak holds for each.
  Heat heat;
  heat.set(5, 6, 0.3f);
  heat.set(6, 6, 0.3f);
  EXPECT_EQ(candidates(heat), (std::vector<int>{at(5, 6), at(6, 6)}));
}

TEST(PeakCandidates, SuppressesWithinTwoPixelsOnly) {
  Heat heat;
  heat.set(5, 5, 0.4f);
  heat.set(7, 7, 0.3f);   // Chebyshev distance 2: inside the 5x5 window, suppressed
  heat.set(5, 8, 0.45f);  // distance 3, and stronger: a peak of its own
  heat.set(12, 5, 0.2f);  // far from everything stronger: a peak
  EXPECT_EQ(candidates(heat), (std::vector<int>{at(5, 5), at(12, 5), at(5, 8)}));
}

TEST(PeakCandidates, SuppressedPixelsStillSuppress) {
  // max_pool2d, not greedy NMS: (9, 8) loses to (7, 7), which itself loses to (5, 5).
  Heat heat;
  heat.set(5, 5, 0.4f);
  heat.set(7, 7, 0.3f);
  heat.set(9, 8, 0.2f);
  EXPECT_EQ(candidates(heat), (std::vector<int>{at(5, 5)}));
}

TEST(PeakCandidates, ThresholdIsStrictAndOrderIsRowMajor) {
  Heat heat;
  heat.set(12, 2, 0.06f);
  heat.set(2, 9, kThreshold);  // heat > threshold is required: equal is not enough
  heat.set(1, 2, 0.07f);
  heat.set(9, 10, 0.051f);
  EXPECT_EQ(candidates(heat), (std::vector<int>{at(1, 2), at(12, 2), at(9, 10)}));
}

TEST(PeakCandidates, BorderPixelsUseTheClippedWindow) {
  // The pool pads with -inf, so corners compare against their in-map neighbours only.
  Heat heat;
  heat.set(0, 0, 0.2f);
  heat.set(kW - 1, kH - 1, 0.2f);
  heat.set(kW - 3, kH - 1, 0.1f);  // within 2 of the corner peak: suppressed
  EXPECT_EQ(candidates(heat), (std::vector<int>{at(0, 0), at(kW - 1, kH - 1)}));
}

TEST(PeakCandidates, CountsWhatDoesNotFitInsteadOfOverflowing) {
  Heat heat;
  for (float& v : heat.v) v = 0.5f;  // one big plateau: every pixel is a peak
  PeakCandidates counts;
  const std::vector<int> kept = candidates(heat, 10, &counts);
  EXPECT_EQ(counts.stored, 10);
  EXPECT_EQ(counts.found, kW * kH);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(kept[i], i);  // the first ones in row-major order
}

TEST(PeakCandidates, RowRangesTogetherFindTheWholeScan) {
  // Peaks suppressed or kept by pixels in the neighbouring range: the windows cross the ranges.
  Heat heat;
  heat.set(3, 3, 0.3f);
  heat.set(4, 5, 0.4f);  // suppresses (3, 3) from the next range
  heat.set(9, 7, 0.2f);
  heat.set(10, 8, 0.2f);  // equal: both peaks, one in each range
  heat.set(1, 11, 0.6f);
  const std::vector<int> whole = candidates(heat);
  for (int split : {1, 4, 8, 11}) {
    std::vector<int> pixels(kW * kH);
    const PeakCandidates top = find_peak_candidates(heat.v.data(), kW, kH, kThreshold, 0, split, pixels.data(), kW * kH);
    const PeakCandidates bottom = find_peak_candidates(heat.v.data(), kW, kH, kThreshold, split, kH,
                                                       pixels.data() + top.stored, kW * kH - top.stored);
    pixels.resize(top.stored + bottom.stored);
    EXPECT_EQ(pixels, whole) << "rows split at " << split;
  }
  EXPECT_EQ(whole, (std::vector<int>{at(4, 5), at(9, 7), at(10, 8), at(1, 11)}));
}

}  // namespace
}  // namespace xfeat
