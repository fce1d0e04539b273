// Deterministic TrackFrames for the stream tests: the same (seed, count) always gives the same
// frame, so a receiver can rebuild what the sender wrote and compare.
#pragma once

#include <cstdint>
#include <random>

#include "xfeat/track_frame.h"

namespace xfeat::stream::testing {

// with_confidence: XFeat*'s per-point confidences in (0.25, 1]; otherwise none (0).
inline void fill_random_frame(uint32_t seed, int count, bool with_homography, TrackFrame* f,
                              bool with_confidence = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> px(-5.0f, 645.0f);  // a little outside 640x480 too
  std::uniform_real_distribution<float> jitter(-3.0f, 3.0f);
  std::uniform_real_distribution<double> h(-2.0, 2.0);
  f->frame = seed;
  f->t_capture_us = 1305031102175304LL + static_cast<int64_t>(seed) * 33333;
  f->latency_ms = std::uniform_real_distribution<float>(0.0f, 80.0f)(rng);
  f->count = count;
  for (int i = 0; i < count; ++i) {
    TrackedPoint& p = f->points[i];
    p.track_id = static_cast<uint32_t>(rng());
    p.x = px(rng);
    p.y = px(rng) * 0.75f;
    p.prev_x = p.x + jitter(rng);
    p.prev_y = p.y + jitter(rng);
    p.age = static_cast<int32_t>(rng() % 1000) + 1;
    p.inlier = (rng() & 1u) != 0;
    p.confidence = with_confidence ? std::uniform_real_distribution<float>(0.25f, 1.0f)(rng) : 0.0f;
  }
  f->has_confidence = with_confidence;
  f->has_homography = with_homography;
  for (int i = 0; i < 9; ++i) f->homography[i] = with_homography ? h(rng) * (i >= 6 ? 1e-4 : 1) : 0;
}

}  // namespace xfeat::stream::testing
