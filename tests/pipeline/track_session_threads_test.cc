// The whole frame loop (TrackSession: extraction split over the pool, the default Lucas–Kanade
// tracker) gives the same tracks, bit for bit, at one thread and at three: the same ids and
// positions in every frame of a textured scene panning by sub-pixel amounts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/emulation.h"
#include "tests/support/run_command.h"
#include "xfeat/pipeline.h"

namespace xfeat {
namespace {

constexpr int kW = 480, kH = 360;

// Frame t of a smooth random texture panned by (1.3 t, 0.7 t) pixels, as a binary PGM.
void write_frame(const std::string& path, int t) {
  std::vector<unsigned char> pixels(static_cast<size_t>(kW) * kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double u = x + 1.3 * t, v = y + 0.7 * t;
      const double s = std::sin(0.21 * u) * std::cos(0.17 * v) + 0.6 * std::sin(0.05 * u + 0.11 * v) +
                       0.4 * std::cos(0.37 * u - 0.29 * v) * std::sin(0.013 * u * 0.5 + 0.31 * v);
      pixels[static_cast<size_t>(y) * kW + x] = static_cast<unsigned char>(std::lround(127.5 + 60 * s));
    }
  std::ofstream f(path, std::ios::binary);
  f << "P5\n" << kW << " " << kH << "\n255\n";
  f.write(reinterpret_cast<const char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
}

struct Collected : FrameObserver {
  std::vector<std::vector<TrackedPoint>> frames;
  void on_frame(const TrackedFrameView& frame) override {
    frames.emplace_back(frame.tracks.points.begin(), frame.tracks.points.begin() + frame.tracks.count);
  }
};

Collected run(const std::string& dir, int threads) {
  TrackSessionOptions options;
  options.source = "images:" + dir;
  options.sink = dir + "/tracks_" + std::to_string(threads) + ".jsonl";
  options.extractor.threads = threads;
  TrackSession session;
  Collected collected;
  Status s = session.open(options);
  EXPECT_TRUE(s.is_ok()) << s.message();
  session.add_observer(&collected);
  while (s && !session.done()) s = session.step();
  EXPECT_TRUE(s.is_ok()) << s.message();
  EXPECT_TRUE(session.close().is_ok());
  return collected;
}

TEST(TrackSessionThreads, TracksDoNotDependOnTheThreadCount) {
  const std::string dir = testing::make_temp_dir("session_threads");
  ASSERT_FALSE(dir.empty());
  const int frames = testing::frames_for_run(6, 3);  // each is seconds under emulation
  for (int t = 0; t < frames; ++t) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04d.pgm", t);
    write_frame(dir + name, t);
  }
  const Collected one = run(dir, 1), three = run(dir, 3);
  ASSERT_EQ(one.frames.size(), static_cast<size_t>(frames));
  ASSERT_EQ(three.frames.size(), one.frames.size());
  size_t tracked = 0;
  for (size_t f = 0; f < one.frames.size(); ++f) {
    ASSERT_EQ(three.frames[f].size(), one.frames[f].size()) << "frame " << f;
    for (size_t k = 0; k < one.frames[f].size(); ++k) {
      const TrackedPoint &a = one.frames[f][k], &b = three.frames[f][k];
      ASSERT_EQ(a.track_id, b.track_id) << "frame " << f;
      ASSERT_EQ(a.x, b.x) << "frame " << f;  // bit for bit
      ASSERT_EQ(a.y, b.y) << "frame " << f;
      ASSERT_EQ(a.prev_x, b.prev_x) << "frame " << f;
      ASSERT_EQ(a.prev_y, b.prev_y) << "frame " << f;
    }
    tracked += one.frames[f].size();
  }
  EXPECT_GT(tracked, 500u * (frames - 1));  // the scene is tracked, not empty
}

}  // namespace
}  // namespace xfeat
