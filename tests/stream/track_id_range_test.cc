// Track ids past 32 bits: a tracker whose counter starts at 2^32 - 10 tracks 100 synthetic frames
// with points coming and going, so ids cross 2^32 at once and keep growing. Tracking never stops,
// ids stay unique, and both stream encodings carry them through their parsers unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <vector>

#include "platform/stream/binary_decoder.h"
#include "platform/stream/frame_encoder.h"
#include "platform/stream/jsonl_parser.h"
#include "xfeat/tracker.h"
#include "tests/track/synthetic_sequence.h"

namespace xfeat::stream {
namespace {

constexpr int kCapacity = 256;
constexpr int kPoints = 200;
constexpr int kFrames = 100;
constexpr TrackId kFirstId = (TrackId{1} << 32) - 10;

void expect_same_tracks(const TrackFrame& sent, const TrackFrame& back, const char* format) {
  SCOPED_TRACE(::testing::Message() << format << ", frame " << sent.frame);
  ASSERT_EQ(back.frame, sent.frame);
  ASSERT_EQ(back.count, sent.count);
  for (int k = 0; k < sent.count; ++k) {
    ASSERT_EQ(back.points[k].track_id, sent.points[k].track_id) << "record " << k;
    ASSERT_EQ(back.points[k].age, sent.points[k].age) << "record " << k;
  }
}

TEST(TrackIdRange, IdsPast32BitsKeepTrackingAndSurviveBothEncodings) {
  TrackerOptions options;
  options.capacity = kCapacity;
  options.first_track_id = kFirstId;
  Tracker tracker(options);
  Features features(kCapacity);
  TrackFrame out(kCapacity), back(kCapacity);
  std::vector<int> point_of;
  xfeat::testing::SyntheticSequence sequence(kPoints, 3);
  FrameEncoder jsonl(StreamFormat::kJsonl, kCapacity, JsonlOptions{});
  FrameEncoder binary(StreamFormat::kBinary, kCapacity, JsonlOptions{});

  std::set<TrackId> ever;         // every id reported before this frame
  std::set<TrackId> previous;     // ids of the frame before
  TrackId highest = 0;
  for (int t = 0; t < kFrames; ++t) {
    const Eigen::Matrix3d h = xfeat::testing::make_homography(0.002 * t, 1.0, 0.5 * t, -0.3 * t, 0, 0);
    // A tenth of the points drops out each frame, in turn: lost tracks end and new ids start.
    sequence.frame(h, [t](int p) { return p % 10 != t % 10; }, 0.01f, &features, &point_of);
    const Status s = tracker.update(features, &out);
    ASSERT_TRUE(s.is_ok()) << "frame " << t << ": " << s.message();
    if (t == 0) continue;
    EXPECT_GT(out.count, kPoints / 2) << "frame " << t << ": tracking goes on";

    std::set<TrackId> current;
    for (int k = 0; k < out.count; ++k) {
      const TrackedPoint& p = out.points[k];
      ASSERT_GE(p.track_id, kFirstId);
      ASSERT_TRUE(current.insert(p.track_id).second) << "id " << p.track_id << " twice in frame " << t;
      const bool continued = previous.count(p.track_id) != 0;
      EXPECT_EQ(continued, p.age > 1) << "id " << p.track_id << " at frame " << t;
      if (!continued) {
        EXPECT_EQ(ever.count(p.track_id), 0u) << "id " << p.track_id << " reused at frame " << t;
      }
      highest = std::max(highest, p.track_id);
    }
    ever.insert(current.begin(), current.end());
    previous = current;

    ASSERT_TRUE(jsonl.encode(out).is_ok());
    ASSERT_TRUE(parse_jsonl(reinterpret_cast<const char*>(jsonl.data()), jsonl.size(), &back).is_ok());
    expect_same_tracks(out, back, "jsonl");
    ASSERT_TRUE(binary.encode(out).is_ok());
    size_t size = 0;
    ASSERT_TRUE(decode_binary(binary.data(), binary.size(), &back, &size).is_ok());
    expect_same_tracks(out, back, "binary");
  }
  EXPECT_GT(highest, TrackId{UINT32_MAX}) << "ids went past 32 bits";
  EXPECT_EQ(tracker.next_track_id(), kFirstId + ever.size()) << "one id per reported track";
}

}  // namespace
}  // namespace xfeat::stream
