// TrackDrawing draws from sub-pixel positions: a point's dot is centred where the point is, to a
// small fraction of a pixel, and a path moved by a fraction of a pixel moves its intensity.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "pipeline/track_drawing.h"

namespace xfeat {
namespace {

constexpr int kW = 48, kH = 40;

// The green-weighted centroid of the drawing, over a black frame.
void centroid(const std::vector<uint8_t>& rgb, double* cx, double* cy) {
  double sum = 0, sx = 0, sy = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double g = rgb[3 * (static_cast<size_t>(y) * kW + x) + 1];
      sum += g, sx += g * x, sy += g * y;
    }
  ASSERT_GT(sum, 0);
  *cx = sx / sum, *cy = sy / sum;
}

struct Scene {
  std::vector<uint8_t> black = std::vector<uint8_t>(kW * kH, 0);
  image::GrayView frame{black.data(), kW, kH, kW};
};

TEST(TrackDrawing, DotsSitAtSubPixelPositions) {
  const Scene scene;
  for (float x : {20.0f, 20.25f, 20.5f, 20.8f})
    for (float y : {15.0f, 15.4f}) {
      TrackDrawing drawing;
      TrackFrame tracks(4);
      tracks.count = 1;
      tracks.points[0] = TrackedPoint{};
      tracks.points[0].track_id = 7;
      tracks.points[0].x = tracks.points[0].prev_x = x;  // no motion: the dot alone
      tracks.points[0].y = tracks.points[0].prev_y = y;
      tracks.points[0].inlier = true;
      double cx, cy;
      centroid(drawing.draw(scene.frame, tracks), &cx, &cy);
      EXPECT_NEAR(cx, x, 0.05) << x << "," << y;
      EXPECT_NEAR(cy, y, 0.05) << x << "," << y;
    }
}

TEST(TrackDrawing, TrailsFollowSubPixelMotion) {
  const Scene scene;
  double previous = 0;
  for (float dy : {0.0f, 0.25f, 0.5f}) {
    TrackDrawing drawing;
    TrackFrame tracks(4);
    tracks.count = 1;
    TrackedPoint& p = tracks.points[0];
    p.track_id = 3, p.prev_x = 5.0f, p.prev_y = 10.0f + dy, p.x = 40.0f, p.y = 10.0f + dy, p.inlier = true;
    const std::vector<uint8_t>& rgb = drawing.draw(scene.frame, tracks);
    // Column 20, far from the dot: the trail's red channel (the dot's is 40 of 255) over rows.
    double sum = 0, sy = 0;
    for (int y = 0; y < kH; ++y) {
      const double r = rgb[3 * (static_cast<size_t>(y) * kW + 20)];
      sum += r, sy += r * y;
    }
    ASSERT_GT(sum, 0);
    EXPECT_NEAR(sy / sum, 10.0 + dy, 0.05);
    if (dy > 0) {
      EXPECT_GT(sy / sum, previous + 0.2);
    }
    previous = sy / sum;
  }
}

}  // namespace
}  // namespace xfeat
