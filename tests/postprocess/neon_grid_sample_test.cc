// sample_bicubic_hwc__neon against the scalar sampler (aarch64 only), bit for bit: every keypoint
// position of XFeat's 480x352 network on its 60x44 descriptor map (last column and row included,
// where taps fall into the padding), random positions in and around the map, and channel counts
// with every tail.
#include "runtime/postprocess/arm/grid_sample_neon.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "runtime/postprocess/grid_sample.h"

namespace xfeat {
namespace {

constexpr uint32_t kSeed = 7767517;

// A w x h map of `channels` interleaved values in [-1, 1], with padding zeros for the taps outside.
struct HwcMap {
  HwcMap(int width, int height, int c, std::mt19937& rng)
      : w(width), h(height), channels(c), values(static_cast<size_t>(width) * height * c), zeros(c, 0.0f) {
    std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
    for (float& v : values) v = dist(rng);
  }
  int w, h, channels;
  std::vector<float> values, zeros;
};

// Both samplers at (gx, gy); out-of-range writes show as a changed sentinel past the channels.
void expect_same_bits(const HwcMap& map, float gx, float gy) {
  constexpr float kSentinel = -12345.678f;
  std::vector<float> expected(map.channels + 1, kSentinel), got(map.channels + 1, kSentinel);
  sample_bicubic_hwc(map.values.data(), map.channels, map.w, map.h, gx, gy, map.zeros.data(), expected.data());
  sample_bicubic_hwc__neon(map.values.data(), map.channels, map.w, map.h, gx, gy, map.zeros.data(), got.data());
  ASSERT_EQ(got[map.channels], kSentinel) << "wrote past " << map.channels << " channels";
  for (int c = 0; c < map.channels; ++c) {
    ASSERT_EQ(std::memcmp(&got[c], &expected[c], sizeof(float)), 0)
        << map.w << "x" << map.h << " map, " << map.channels << " channels, grid (" << gx << ", " << gy
        << ") channel " << c << ": neon " << got[c] << " scalar " << expected[c];
  }
}

TEST(SampleBicubicHwcNeon, EveryXFeatKeypointPosition) {
  constexpr int kNetW = 480, kNetH = 352;
  std::mt19937 rng(kSeed);
  const HwcMap map(kNetW / 8, kNetH / 8, 64, rng);
  for (int y = 0; y < kNetH; ++y)
    for (int x = 0; x < kNetW; ++x) {
      expect_same_bits(map, grid_from_pixel(static_cast<float>(x), kNetW), grid_from_pixel(static_cast<float>(y), kNetH));
      if (HasFatalFailure()) return;
    }
}

TEST(SampleBicubicHwcNeon, RandomPositionsInAndAroundTheMap) {
  std::mt19937 rng(kSeed);
  // Up to 1.2 past the [-1, 1] grid: whole neighbourhoods in the padding, and partial ones.
  std::uniform_real_distribution<float> grid(-1.2f, 1.2f);
  for (int channels : {1, 3, 4, 5, 8, 63, 64, 67}) {
    for (int size : {1, 2, 5, 17}) {
      const HwcMap map(size + 3, size, channels, rng);
      for (int i = 0; i < 2000; ++i) {
        expect_same_bits(map, grid(rng), grid(rng));
        if (HasFatalFailure()) return;
      }
    }
  }
}

TEST(SampleBicubicHwcNeon, GridCornersAndEdges) {
  std::mt19937 rng(kSeed);
  const HwcMap map(60, 44, 64, rng);
  for (float gx : {-1.0f, -0.999f, 0.0f, 0.999f, 1.0f})
    for (float gy : {-1.0f, -0.999f, 0.0f, 0.999f, 1.0f}) expect_same_bits(map, gx, gy);
}

}  // namespace
}  // namespace xfeat
