// The live view's server against bad and hostile clients, with a "tracker" thread publishing
// frames all along: each case gets its status or a closed connection, the server keeps serving,
// the publisher never waits, and no descriptor is left open (/proc/self/fd before and after).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "platform/view/view_server.h"
#include "tests/view/view_client.h"

namespace xfeat::view {
namespace {

using namespace xfeat::view::testing;

constexpr int kWidth = 160, kHeight = 120, kCapacity = 64;

// A fake tracker: publishes a moving gradient with a few tracks as fast as it can, counting the
// frames, so a test can check that publishing went on whatever the clients did.
class Publisher {
 public:
  explicit Publisher(ViewFeed& feed) : feed_(feed), thread_([this] { run(); }) {}
  ~Publisher() {
    stop_ = true;
    thread_.join();
  }
  uint64_t frames() const { return frames_.load(); }

 private:
  void run() {
    std::vector<uint8_t> pixels(kWidth * kHeight);
    TrackFrame tracks(kCapacity);
    while (!stop_) {
      const uint64_t i = frames_.load();
      // Noise: JPEGs of ~15 kB, so a client that stops reading fills its buffers quickly.
      for (auto& p : pixels) p = static_cast<uint8_t>((seed_ = seed_ * 1664525u + 1013904223u) >> 24);
      tracks.frame = i;
      tracks.count = 3;
      for (int k = 0; k < 3; ++k) tracks.points[k] = TrackedPoint{uint32_t(k), 10.f * k, 5.f, 10.f * k, 4.f, 2, true};
      FrameFacts facts;
      facts.frames_tracked = i + 1;
      feed_.publish(image::GrayView{pixels.data(), kWidth, kHeight, kWidth}, tracks, facts);
      frames_.fetch_add(1);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  ViewFeed& feed_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> frames_{0};
  uint32_t seed_ = 1;
  std::thread thread_;
};

class ViewServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fds_before_ = open_fd_count();
    ViewOptions options;
    options.port = 0;
    options.fps = 50;
    options.max_viewers = 2;
    options.request_timeout_ms = 300;
    options.stalled_stream_ms = 800;
    ASSERT_TRUE(ViewServer::start(options, kWidth, kHeight, kCapacity, &server_).is_ok());
    publisher_ = std::make_unique<Publisher>(server_->feed());
  }
  void TearDown() override {
    // The server still answers, and the tracker went on publishing through all of it. Slots of
    // connections a test just closed free up when the server thread notices the close, so a 503
    // may come first: wait for the 200 (a generous deadline, not a timing assumption).
    std::string answer;
    for (int attempt = 0; attempt < 200; ++attempt) {
      answer = status_line(fetch(server_->port(), "GET /stats HTTP/1.1\r\n\r\n"));
      if (answer != "HTTP/1.1 503 Service Unavailable") break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    EXPECT_EQ(answer, "HTTP/1.1 200 OK");
    const uint64_t before = publisher_->frames();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_GT(publisher_->frames(), before);
    publisher_.reset();
    server_->stop();
    server_.reset();
    EXPECT_EQ(open_fd_count(), fds_before_) << "descriptors leaked";
  }
  int port() const { return server_->port(); }

  int fds_before_ = 0;
  std::unique_ptr<ViewServer> server_;
  std::unique_ptr<Publisher> publisher_;
};

TEST_F(ViewServerTest, ServesThePageAndStats) {
  const std::string page = fetch(port(), "GET / HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(status_line(page), "HTTP/1.1 200 OK");
  EXPECT_NE(page.find("<canvas id=\"view\""), std::string::npos);
  EXPECT_EQ(page.find("http://"), std::string::npos) << "the page must load nothing from elsewhere";
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const std::string stats = fetch(port(), "GET /stats HTTP/1.1\r\n\r\n");
  EXPECT_NE(stats.find("\"fps\":"), std::string::npos);
  EXPECT_NE(stats.find("\"width\":160"), std::string::npos);
  const std::string head = fetch(port(), "HEAD / HTTP/1.1\r\n\r\n");
  EXPECT_EQ(status_line(head), "HTTP/1.1 200 OK");
  EXPECT_EQ(head.find("<canvas"), std::string::npos);
}

TEST_F(ViewServerTest, UnknownPathIs404AndOtherMethods405) {
  EXPECT_EQ(status_line(fetch(port(), "GET /etc/passwd HTTP/1.1\r\n\r\n")), "HTTP/1.1 404 Not Found");
  EXPECT_EQ(status_line(fetch(port(), "GET /../stats HTTP/1.1\r\n\r\n")), "HTTP/1.1 404 Not Found");
  const std::string post = fetch(port(), "POST /stats HTTP/1.1\r\n\r\n");
  EXPECT_EQ(status_line(post), "HTTP/1.1 405 Method Not Allowed");
  EXPECT_NE(post.find("Allow: GET, HEAD"), std::string::npos);
}

TEST_F(ViewServerTest, A100kBRequestLineIs414) {
  const std::string request = "GET /" + std::string(100 * 1024, 'a') + " HTTP/1.1\r\n\r\n";
  EXPECT_EQ(status_line(fetch(port(), request)), "HTTP/1.1 414 URI Too Long");
}

TEST_F(ViewServerTest, AThousandHeadersAre431) {
  std::string request = "GET / HTTP/1.1\r\n";
  for (int i = 0; i < 1000; ++i) request += "X-Header-" + std::to_string(i) + ": value\r\n";
  request += "\r\n";
  EXPECT_EQ(status_line(fetch(port(), request)), "HTTP/1.1 431 Request Header Fields Too Large");
}

TEST_F(ViewServerTest, NonHttpBytesAre400) {
  EXPECT_EQ(status_line(fetch(port(), std::string("\x16\x03\x01\x00\xa5\x01\x00\x00\xa1\x03\x03", 11))),
            "HTTP/1.1 400 Bad Request");
  EXPECT_EQ(status_line(fetch(port(), "hello there\r\n\r\n")), "HTTP/1.1 400 Bad Request");
}

TEST_F(ViewServerTest, ARequestThatNeverFinishesTimesOut) {
  // Slowloris: a byte now and then, never the end of the headers.
  const int fd = connect_local(port());
  ASSERT_GE(fd, 0);
  send_all(fd, "GET / HTTP/1.1\r\n");
  bool closed = false;
  std::string got;
  for (int i = 0; i < 40 && !closed; ++i) {
    send_all(fd, "X");  // fails once the server has closed
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 0) > 0) {
      got += read_some(fd, 200);
      closed = true;
    }
  }
  ::close(fd);
  EXPECT_TRUE(closed) << "the server kept a request open past its timeout";
  EXPECT_EQ(status_line(got), "HTTP/1.1 408 Request Timeout");
}

TEST_F(ViewServerTest, TwoHundredConnectionsAtOnce) {
  std::vector<int> fds;
  for (int i = 0; i < 200; ++i) {
    const int fd = connect_local(port());
    if (fd < 0) continue;
    send_all(fd, "GET /stats HTTP/1.1\r\n\r\n");
    fds.push_back(fd);
  }
  // Answers: the figures, 503 once every slot is taken, or 408 for a request accepted late in
  // the flood (its 300 ms ran out while the test was still connecting).
  int ok = 0, busy = 0, closed = 0;
  for (int fd : fds) {
    const std::string line = status_line(read_some(fd, 3000));
    if (line == "HTTP/1.1 200 OK")
      ++ok;
    else if (line == "HTTP/1.1 503 Service Unavailable" || line == "HTTP/1.1 408 Request Timeout")
      ++busy;
    else if (line.empty())
      ++closed;
    else
      ADD_FAILURE() << "unexpected answer: " << line;
    ::close(fd);
  }
  EXPECT_EQ(ok + busy + closed, static_cast<int>(fds.size()));
  EXPECT_GE(ok, 1);
  EXPECT_GE(busy, 1) << "the connection cap never applied";
}

TEST_F(ViewServerTest, StreamsCarryFramesAndClientsMayLeaveMidStream) {
  for (const char* path : {"/stream.mjpg", "/tracks"}) {
    const int fd = connect_local(port());
    ASSERT_GE(fd, 0);
    send_all(fd, std::string("GET ") + path + " HTTP/1.1\r\n\r\n");
    const std::string got = read_some(fd, 500, 4000);
    EXPECT_EQ(status_line(got), "HTTP/1.1 200 OK") << path;
    if (std::string(path) == "/stream.mjpg")
      EXPECT_NE(got.find("Content-Type: image/jpeg"), std::string::npos);
    else
      EXPECT_NE(got.find("event: tracks\ndata: {\"frame\":"), std::string::npos);
    ::close(fd);  // in the middle of a part
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(server_->counters().viewers, 0);
}

TEST_F(ViewServerTest, AStalledViewerLosesFramesAndIsClosed) {
  const int fd = connect_local(port(), 4096);
  ASSERT_GE(fd, 0);
  send_all(fd, "GET /stream.mjpg HTTP/1.1\r\n\r\n");
  // Never read: the socket buffers fill, then every view frame is lost for this client.
  for (int i = 0; i < 100 && server_->counters().frames_lost == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_GT(server_->counters().frames_lost, 0u);
  // A second viewer still gets frames.
  const int other = connect_local(port());
  send_all(other, "GET /tracks HTTP/1.1\r\n\r\n");
  EXPECT_NE(read_some(other, 500, 2000).find("event: tracks"), std::string::npos);
  ::close(other);
  // Past stalled_stream_ms the stalled one is closed.
  for (int i = 0; i < 150 && server_->counters().viewers > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(server_->counters().viewers, 0);
  ::close(fd);
}

TEST_F(ViewServerTest, ViewersBeyondTheCapGet503) {
  std::vector<int> fds;
  for (int i = 0; i < 3; ++i) {
    fds.push_back(connect_local(port()));
    send_all(fds.back(), "GET /tracks HTTP/1.1\r\n\r\n");
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  }
  EXPECT_EQ(status_line(read_some(fds[0], 200, 100)), "HTTP/1.1 200 OK");
  EXPECT_EQ(status_line(read_some(fds[2], 500)), "HTTP/1.1 503 Service Unavailable");
  for (int fd : fds) ::close(fd);
}

}  // namespace
}  // namespace xfeat::view
