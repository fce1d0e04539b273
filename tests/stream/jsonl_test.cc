// JSON Lines: the exact documented text for a small frame, writer -> parser round trips on random
// frames (0 to 4096 tracks, with and without homography and XFeat* confidences), and the parser's
// refusals.
#include <gtest/gtest.h>

#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "platform/stream/jsonl_format.h"
#include "platform/stream/jsonl_parser.h"
#include "tests/stream/random_frames.h"

namespace xfeat::stream {
namespace {

using testing::fill_random_frame;

// Pixels are written with 3 decimals: a read-back value is within half a thousandth of a pixel
// (plus float rounding of the parsed decimal).
constexpr float kPixelTolerance = 0.0005f + 1e-4f;

std::string format(const TrackFrame& f, bool reference_mode = false) {
  std::vector<char> buf(jsonl_max_bytes(f.capacity()));
  size_t length = 0;
  const Status s = format_jsonl(f, JsonlOptions{reference_mode}, buf.data(), buf.size(), &length);
  EXPECT_TRUE(s.is_ok()) << s.message();
  EXPECT_EQ(buf[length], '\0');
  return std::string(buf.data(), length);
}

TrackFrame documented_example() {
  TrackFrame f(4);
  f.frame = 12;
  f.t_capture_us = 1305031102175304;
  f.latency_ms = 18.25f;
  f.count = 2;
  f.points[0] = {7, 101.25f, 55.5f, 100.875f, 55.125f, 3, true};
  f.points[1] = {9, 300.0f, 17.0625f, 301.5f, 16.9375f, 1, false};
  return f;
}

TEST(Jsonl, MatchesTheDocumentedExample) {
  TrackFrame f = documented_example();
  EXPECT_EQ(format(f),
            "{\"frame\":12,\"t_capture_us\":1305031102175304,\"latency_ms\":18.250,\"count\":2,"
            "\"tracks\":[[7,101.250,55.500,100.875,55.125,3,1],"
            "[9,300.000,17.062,301.500,16.938,1,0]]}\n");

  EXPECT_EQ(format(f, /*reference_mode=*/true),
            "{\"frame\":12,\"t_capture_us\":1305031102175304,\"latency_ms\":18.250,\"count\":2,"
            "\"tracks\":[[7,101.250,55.500,100.875,55.125,3,1],"
            "[9,300.000,17.062,301.500,16.938,1,0]],\"homography\":null}\n");

  f.has_homography = true;
  const double h[9] = {1.0, 0.0, 12.5, 0.0, 1.0, -3.25, 0.0, 0.0, 1.0};
  for (int i = 0; i < 9; ++i) f.homography[i] = h[i];
  f.count = 0;
  EXPECT_EQ(format(f, true),
            "{\"frame\":12,\"t_capture_us\":1305031102175304,\"latency_ms\":18.250,\"count\":0,"
            "\"tracks\":[],\"homography\":[1,0,12.5,0,1,-3.25,0,0,1]}\n");
}

TEST(Jsonl, XFeatStarFramesCarryOneConfidencePerTrack) {
  TrackFrame f = documented_example();
  f.has_confidence = true;
  f.points[0].confidence = 0.875f;
  f.points[1].confidence = 0.2578125f;  // exact floats: 3 decimals round them without ties
  const std::string line = format(f, /*reference_mode=*/true);
  EXPECT_EQ(line,
            "{\"frame\":12,\"t_capture_us\":1305031102175304,\"latency_ms\":18.250,\"count\":2,"
            "\"tracks\":[[7,101.250,55.500,100.875,55.125,3,1],"
            "[9,300.000,17.062,301.500,16.938,1,0]],\"confidence\":[0.875,0.258],\"homography\":null}\n");
  TrackFrame back(4);
  ASSERT_TRUE(parse_jsonl(line.data(), line.size(), &back).is_ok());
  EXPECT_TRUE(back.has_confidence);
  EXPECT_FLOAT_EQ(back.points[0].confidence, 0.875f);
  EXPECT_FLOAT_EQ(back.points[1].confidence, 0.258f);
  // A sparse frame read into the same storage has none.
  const std::string sparse = format(documented_example());
  ASSERT_TRUE(parse_jsonl(sparse.data(), sparse.size(), &back).is_ok());
  EXPECT_FALSE(back.has_confidence);
}

void expect_same_frame(const TrackFrame& a, const TrackFrame& b) {
  ASSERT_EQ(a.frame, b.frame);
  EXPECT_EQ(a.t_capture_us, b.t_capture_us);
  EXPECT_NEAR(a.latency_ms, b.latency_ms, kPixelTolerance);
  ASSERT_EQ(a.count, b.count);
  for (int i = 0; i < a.count; ++i) {
    const TrackedPoint& p = a.points[i];
    const TrackedPoint& q = b.points[i];
    ASSERT_EQ(p.track_id, q.track_id) << "track " << i;
    EXPECT_NEAR(p.x, q.x, kPixelTolerance) << "track " << i;
    EXPECT_NEAR(p.y, q.y, kPixelTolerance) << "track " << i;
    EXPECT_NEAR(p.prev_x, q.prev_x, kPixelTolerance) << "track " << i;
    EXPECT_NEAR(p.prev_y, q.prev_y, kPixelTolerance) << "track " << i;
    EXPECT_EQ(p.age, q.age) << "track " << i;
    EXPECT_EQ(p.inlier, q.inlier) << "track " << i;
  }
  ASSERT_EQ(a.has_homography, b.has_homography);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(a.homography[i], b.homography[i]) << "h" << i;  // exact
  ASSERT_EQ(a.has_confidence, b.has_confidence);
  if (a.has_confidence) {
    for (int i = 0; i < a.count; ++i) EXPECT_NEAR(a.points[i].confidence, b.points[i].confidence, kPixelTolerance);
  }
}

TEST(Jsonl, RoundTripsRandomFrames) {
  const int counts[] = {0, 1, 2, 17, 500, 4096};
  uint32_t seed = 1;
  for (int count : counts) {
    for (int with_h = 0; with_h < 2; ++with_h) {
      for (int reference_mode = 0; reference_mode < 2; ++reference_mode) {
        // XFeat* tracking is reference-frame mode only: confidences come with it.
        const bool with_confidence = reference_mode != 0 && count % 2 == 1;
        SCOPED_TRACE(::testing::Message() << "count " << count << " homography " << with_h
                                          << " reference_mode " << reference_mode << " confidence "
                                          << with_confidence);
        TrackFrame sent(4096), received(4096);
        fill_random_frame(seed++, count, with_h != 0, &sent, with_confidence);
        const std::string line = format(sent, reference_mode != 0);
        ASSERT_EQ(line.back(), '\n');
        ASSERT_EQ(line.find('\n'), line.size() - 1) << "one frame, one line";
        EXPECT_EQ(line.find("\"homography\"") != std::string::npos, with_h || reference_mode);
        const Status s = parse_jsonl(line.data(), line.size(), &received);
        ASSERT_TRUE(s.is_ok()) << s.message();
        expect_same_frame(sent, received);
      }
    }
  }
}

TEST(Jsonl, WorstCaseValuesFitTheDocumentedBound) {
  TrackFrame f(64);
  f.frame = UINT64_MAX;
  f.t_capture_us = INT64_MIN;
  f.latency_ms = -FLT_MAX;
  f.count = f.capacity();
  for (TrackedPoint& p : f.points) {
    p = {UINT64_MAX, -FLT_MAX, -999999.9f, -1.17549435e-38f, -FLT_MAX, INT32_MIN, true, -FLT_MAX};
  }
  f.has_homography = true;
  f.has_confidence = true;
  for (double& h : f.homography) h = -2.2250738585072014e-308;
  std::vector<char> buf(jsonl_max_bytes(f.capacity()));
  size_t length = 0;
  const Status s = format_jsonl(f, JsonlOptions{}, buf.data(), buf.size(), &length);
  ASSERT_TRUE(s.is_ok()) << s.message();
  EXPECT_LT(length, buf.size());
  TrackFrame back(64);
  ASSERT_TRUE(parse_jsonl(buf.data(), length, &back).is_ok());
  EXPECT_EQ(back.frame, UINT64_MAX);
  EXPECT_EQ(back.t_capture_us, INT64_MIN);
  EXPECT_EQ(back.points[63].track_id, UINT64_MAX);
  EXPECT_EQ(back.points[63].age, INT32_MIN);
  EXPECT_EQ(back.points[63].x, -FLT_MAX);  // beyond 1e9 the shortest exact form is used
  EXPECT_EQ(back.homography[8], -2.2250738585072014e-308);
}

TEST(Jsonl, NonFiniteNumbersBecomeNullAndReadBackAsNaN) {
  TrackFrame f = documented_example();
  f.points[0].x = std::numeric_limits<float>::quiet_NaN();
  f.points[1].prev_y = std::numeric_limits<float>::infinity();
  const std::string line = format(f);
  EXPECT_NE(line.find("[7,null,55.500"), std::string::npos) << line;
  EXPECT_NE(line.find("301.500,null,1,0]"), std::string::npos) << line;
  TrackFrame back(4);
  ASSERT_TRUE(parse_jsonl(line.data(), line.size(), &back).is_ok());
  EXPECT_TRUE(std::isnan(back.points[0].x));
  EXPECT_TRUE(std::isnan(back.points[1].prev_y));
}

TEST(Jsonl, TooSmallABufferIsAnError) {
  const TrackFrame f = documented_example();
  const std::string line = format(f);
  std::vector<char> buf(line.size());  // no room for the NUL
  size_t length = 123;
  const Status s = format_jsonl(f, JsonlOptions{}, buf.data(), buf.size(), &length);
  EXPECT_FALSE(s.is_ok());
  EXPECT_EQ(length, 0u);
  EXPECT_NE(std::string(s.message()).find("too small"), std::string::npos) << s.message();
}

TEST(Jsonl, ParserAcceptsOtherSpellingsAndUnknownKeys) {
  const std::string line =
      " { \"version\" : {\"nested\":[1,{\"a\":\"x\\\"y\"}]}, \"tracks\" : [ [ 1 , 2.5 , 3 , 4 , 5 ,"
      " 6 , true ] , [2,0,0,0,0,1,false] ], \"latency_ms\":1e1, \"t_capture_us\": -5,"
      " \"frame\": 3 , \"homography\": [1,0,0,0,1,0,0,0,1] }\r\n";
  TrackFrame f(8);
  const Status s = parse_jsonl(line.data(), line.size(), &f);
  ASSERT_TRUE(s.is_ok()) << s.message();
  EXPECT_EQ(f.frame, 3u);
  EXPECT_EQ(f.t_capture_us, -5);
  EXPECT_EQ(f.latency_ms, 10.0f);
  ASSERT_EQ(f.count, 2);
  EXPECT_EQ(f.points[0].x, 2.5f);
  EXPECT_TRUE(f.points[0].inlier);
  EXPECT_FALSE(f.points[1].inlier);
  EXPECT_TRUE(f.has_homography);
}

TEST(Jsonl, ParserRefusesMalformedLines) {
  const char* bad[] = {
      "",
      "[]",
      "{\"frame\":1,\"t_capture_us\":2,\"latency_ms\":3}",                        // no tracks
      "{\"t_capture_us\":2,\"latency_ms\":3,\"tracks\":[]}",                      // no frame
      "{\"frame\":1.5,\"t_capture_us\":2,\"latency_ms\":3,\"tracks\":[]}",        // not an integer
      "{\"frame\":1,\"t_capture_us\":2,\"latency_ms\":3,\"count\":1,\"tracks\":[]}",
      "{\"frame\":1,\"t_capture_us\":2,\"latency_ms\":3,\"tracks\":[[1,2,3,4,5,6]]}",
      "{\"frame\":1,\"t_capture_us\":2,\"latency_ms\":3,\"tracks\":[[1,2,3,4,5,6,2]]}",
      "{\"frame\":1,\"t_capture_us\":2,\"latency_ms\":3,\"tracks\":[],\"homography\":[1,2]}",
      "{\"frame\":1,\"t_capture_us\":2,\"latency_ms\":3,\"tracks\":[],\"confidence\":[0.5]}",  // one too many
      "{\"frame\":1,\"t_capture_us\":2,\"latency_ms\":3,\"confidence\":[],\"tracks\":[[1,2,3,4,5,6,1]]}",
      "{\"frame\":1,\"t_capture_us\":2,\"latency_ms\":3,\"tracks\":[],\"confidence\":0.5}",
      "{\"frame\":1,\"t_capture_us\":2,\"latency_ms\":3,\"tracks\":[]} x",
      "{\"frame\":1,\"t_capture_us\":2,\"latency_ms\":3,\"tracks\":[[1,2,3,4,5,6,1]",  // cut
  };
  for (const char* line : bad) {
    TrackFrame f(8);
    EXPECT_FALSE(parse_jsonl(line, std::strlen(line), &f).is_ok()) << line;
  }
}

TEST(Jsonl, ParserRefusesMoreTracksThanTheOutputHolds) {
  TrackFrame sent(10), small(9);
  fill_random_frame(5, 10, false, &sent);
  const std::string line = format(sent);
  const Status s = parse_jsonl(line.data(), line.size(), &small);
  EXPECT_FALSE(s.is_ok());
  EXPECT_NE(std::string(s.message()).find("more tracks"), std::string::npos) << s.message();
}

TEST(Jsonl, EveryPrefixOfALineIsRefused) {
  TrackFrame sent(8), back(8);
  fill_random_frame(9, 3, true, &sent);
  const std::string line = format(sent, true);
  const size_t content = line.size() - 1;  // without the '\n'
  for (size_t n = 0; n < content; ++n) {
    EXPECT_FALSE(parse_jsonl(line.data(), n, &back).is_ok()) << line.substr(0, n);
  }
  EXPECT_TRUE(parse_jsonl(line.data(), content, &back).is_ok());
}

}  // namespace
}  // namespace xfeat::stream
