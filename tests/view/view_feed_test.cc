// The tracker-to-server hand-over: newest frame wins, nothing is taken twice, and publishing (the
// tracking thread's whole part of the live view) never touches the heap; nor does the server
// thread while it streams tracks (only JPEG encoding allocates, inside libjpeg: jpeg_encoder.h).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "platform/view/view_feed.h"
#include "platform/view/view_server.h"
#include "tests/support/allocation_counter.h"
#include "tests/view/view_client.h"

namespace xfeat::view {
namespace {

using xfeat::testing::AllocationCounter;

TEST(ViewFeed, NewestFrameWinsAndIsTakenOnce) {
  ViewFeed feed(8, 4, 16);
  EXPECT_EQ(feed.take(), nullptr);
  std::vector<uint8_t> pixels(8 * 4);
  TrackFrame tracks(16);
  for (int i = 1; i <= 3; ++i) {
    tracks.frame = static_cast<uint64_t>(i);
    tracks.count = i;
    pixels[0] = static_cast<uint8_t>(i);
    ASSERT_TRUE(feed.publish(image::GrayView{pixels.data(), 8, 4, 8}, tracks, FrameFacts{}));
  }
  const ViewFrame* f = feed.take();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->tracks.frame, 3u);
  EXPECT_EQ(f->tracks.count, 3);
  EXPECT_EQ(f->pixels[0], 3);
  EXPECT_EQ(feed.take(), nullptr);
  EXPECT_EQ(feed.published(), 3u);
}

TEST(ViewFeed, RefusesFramesLargerThanItsSlots) {
  ViewFeed feed(8, 4, 16);
  std::vector<uint8_t> pixels(16 * 4);
  EXPECT_FALSE(feed.publish(image::GrayView{pixels.data(), 16, 4, 16}, TrackFrame(16), FrameFacts{}));
}

TEST(ViewFeed, PublishDoesNotAllocate) {
  ASSERT_EQ(AllocationCounter::probe(), 2);
  ViewFeed feed(480, 360, 4096);
  std::vector<uint8_t> pixels(480 * 360, 7);
  TrackFrame tracks(4096);
  tracks.count = 4096;
  AllocationCounter::start();
  for (int i = 0; i < 10; ++i) {
    feed.publish(image::GrayView{pixels.data(), 480, 360, 480}, tracks, FrameFacts{});
    if (i % 3 == 0) feed.take();
  }
  AllocationCounter::stop();
  EXPECT_EQ(AllocationCounter::count(), 0);
}

TEST(ViewServer, StreamingTracksDoesNotAllocateOnAnyThread) {
  ASSERT_EQ(AllocationCounter::probe(), 2);
  ViewOptions options;
  options.port = 0;
  options.fps = 50;
  std::unique_ptr<ViewServer> server;
  ASSERT_TRUE(ViewServer::start(options, 64, 48, 32, &server).is_ok());
  const int viewer = testing::connect_local(server->port());
  ASSERT_GE(viewer, 0);
  ASSERT_TRUE(testing::send_all(viewer, "GET /tracks HTTP/1.1\r\n\r\n"));
  while (server->counters().viewers == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::vector<uint8_t> pixels(64 * 48, 9);
  TrackFrame tracks(32);
  tracks.count = 32;
  AllocationCounter::start();
  for (int i = 0; i < 40; ++i) {
    tracks.frame = static_cast<uint64_t>(i);
    server->feed().publish(image::GrayView{pixels.data(), 64, 48, 64}, tracks, FrameFacts{});
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  AllocationCounter::stop();
  const uint64_t sent = server->counters().frames_sent;
  EXPECT_EQ(AllocationCounter::count(), 0);
  EXPECT_GT(sent, 5u) << "the viewer was not sent frames while counting";
  EXPECT_NE(testing::read_some(viewer, 200, 4096).find("event: tracks"), std::string::npos);
  ::close(viewer);
  server->stop();
}

}  // namespace
}  // namespace xfeat::view
