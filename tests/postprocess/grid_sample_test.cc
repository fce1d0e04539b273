// Sampling rules against PyTorch. Expected values come from F.grid_sample (torch 1.13, CPU) on
// the maps below with the reference's grid 2 * (pos / (W - 1, H - 1)) - 1, printed with %.9g;
// the implementation reproduces them bit for bit, so equality is exact.
#include "runtime/postprocess/grid_sample.h"

#include <gtest/gtest.h>

namespace xfeat {
namespace {

// Full (network) resolution of these tests; the sampled maps are its 1/8, 4 x 3.
constexpr int kFullW = 32, kFullH = 24;
constexpr int kMapW = 4, kMapH = 3, kChannels = 2;

// Two hand-chosen 3 x 4 planes (CHW).
constexpr float kMap[kChannels * kMapH * kMapW] = {
    0.10f, -0.20f, 0.30f, 0.40f,  0.50f, 0.60f, -0.70f, 0.80f, 0.90f, 1.00f, 1.10f, -1.20f,
    1.5f,  0.25f,  -0.75f, 2.0f,  -1.0f, 0.5f,  0.125f, 0.0f,  0.3f,  -0.6f, 0.9f,  1.2f};

struct Probe {
  int x, y;               // pixel at full resolution
  float expected[kChannels];
};

float gx_of(int x) { return grid_from_pixel(static_cast<float>(x), kFullW); }
float gy_of(int y) { return grid_from_pixel(static_cast<float>(y), kFullH); }

TEST(GridSample, NearestMatchesTorch) {
  const Probe probes[] = {
      {0, 0, {0.100000001f, 1.5f}},         {5, 7, {0.100000001f, 1.5f}},
      {13, 11, {0.600000024f, 0.5f}},       {31, 23, {0.0f, 0.0f}},
      {30, 2, {0.400000006f, 2.0f}},        {17, 20, {1.10000002f, 0.899999976f}},
      {31, 0, {0.0f, 0.0f}},                {0, 23, {0.899999976f, 0.300000012f}},
  };
  for (const Probe& p : probes) {
    for (int c = 0; c < kChannels; ++c) {
      EXPECT_EQ(sample_nearest(kMap + c * kMapW * kMapH, kMapW, kMapH, gx_of(p.x), gy_of(p.y)),
                p.expected[c])
          << "pixel (" << p.x << ", " << p.y << ") channel " << c;
    }
  }
}

TEST(GridSample, NearestAtFullResolutionReadsThePixelExceptOnTheLastColumnAndRow) {
  // A keypoint on column W-1 unnormalises to W - 0.5, which rounds (half to even) to W: padding.
  float ramp[kFullW * kFullH];
  for (int i = 0; i < kFullW * kFullH; ++i) ramp[i] = static_cast<float>(i);
  for (int y = 0; y < kFullH; ++y) {
    for (int x = 0; x < kFullW; ++x) {
      const bool on_far_border = x == kFullW - 1 || y == kFullH - 1;
      EXPECT_EQ(sample_nearest(ramp, kFullW, kFullH, gx_of(x), gy_of(y)),
                on_far_border ? 0.0f : ramp[y * kFullW + x])
          << "pixel (" << x << ", " << y << ")";
    }
  }
}

TEST(GridSample, BilinearMatchesTorch) {
  const Probe probes[] = {
      {0, 0, {0.0250000004f, 0.375f}},          {5, 7, {0.245652154f, 0.450824112f}},
      {13, 11, {0.338008493f, 0.40993166f}},    {31, 23, {-0.300000012f, 0.300000012f}},
      {30, 2, {0.19144465f, 0.957223237f}},     {17, 20, {0.953120828f, 0.392461568f}},
      {31, 0, {0.100000001f, 0.5f}},            {0, 23, {0.224999994f, 0.075000003f}},
  };
  for (const Probe& p : probes) {
    for (int c = 0; c < kChannels; ++c) {
      EXPECT_EQ(sample_bilinear(kMap + c * kMapW * kMapH, kMapW, kMapH, gx_of(p.x), gy_of(p.y)),
                p.expected[c])
          << "pixel (" << p.x << ", " << p.y << ") channel " << c;
    }
  }
}

TEST(GridSample, BicubicMatchesTorch) {
  // Includes corners, where most of the 4x4 taps fall into the zero padding.
  const Probe probes[] = {
      {0, 0, {0.0238281265f, 0.574951172f}},    {5, 7, {0.243528336f, 0.602046728f}},
      {13, 11, {0.322281599f, 0.590084732f}},   {31, 23, {-0.534960926f, 0.374047846f}},
      {30, 2, {0.168026209f, 1.4148494f}},      {17, 20, {1.32902479f, 0.363522917f}},
      {31, 0, {0.0736328065f, 0.747924805f}},   {0, 23, {0.239062503f, 0.199218765f}},
  };
  // The sampler reads channels interleaved per position (HWC).
  float map_hwc[kChannels * kMapH * kMapW];
  for (int c = 0; c < kChannels; ++c)
    for (int i = 0; i < kMapW * kMapH; ++i) map_hwc[i * kChannels + c] = kMap[c * kMapW * kMapH + i];
  const float zeros[kChannels] = {};
  for (const Probe& p : probes) {
    float out[kChannels];
    sample_bicubic_hwc(map_hwc, kChannels, kMapW, kMapH, gx_of(p.x), gy_of(p.y), zeros, out);
    for (int c = 0; c < kChannels; ++c) {
      EXPECT_EQ(out[c], p.expected[c]) << "pixel (" << p.x << ", " << p.y << ") channel " << c;
    }
  }
}

TEST(GridSample, BicubicReproducesAConstantInside) {
  // The cubic weights sum to 1; far from the border a constant map stays (nearly) constant.
  float ones[kChannels * kMapW * kMapH];
  for (float& v : ones) v = 1.0f;
  float out[kChannels];
  const float zeros[kChannels] = {};
  sample_bicubic_hwc(ones, kChannels, kMapW, kMapH, 0.0f, 0.0f, zeros, out);  // centre of the map
  EXPECT_NEAR(out[0], 1.0f, 1e-6f);
  EXPECT_NEAR(out[1], 1.0f, 1e-6f);
}

}  // namespace
}  // namespace xfeat
