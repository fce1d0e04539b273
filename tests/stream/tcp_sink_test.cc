// The TCP sink on 127.0.0.1 (kernel-chosen ports): a stalled client loses frames without slowing
// the writer while a reading client gets every frame intact; clients that vanish mid-stream are
// dropped cleanly (no SIGPIPE); late clients start on a frame boundary; a new client gets a slot
// even when non-reading connections hold them all, at 1 and at 30 FPS; clients that stop reading
// are evicted; connect/disconnect cycles leave no descriptor behind.
// Nothing depends on timing: tests wait for events (a client accepted, a frame received) with
// generous deadlines, so a loaded machine or an emulator only makes them slower.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "platform/stream/binary_decoder.h"
#include "platform/stream/frame_encoder.h"
#include "platform/stream/jsonl_parser.h"
#include "platform/stream/tcp_sink.h"
#include "tests/stream/random_frames.h"

namespace xfeat::stream {
namespace {

using Clock = std::chrono::steady_clock;
using testing::fill_random_frame;

constexpr int kCapacity = 256;
constexpr int kReceiveTimeoutSeconds = 5;
constexpr auto kWaitLimit = std::chrono::seconds(120);  // generous: only a hang reaches it

int track_count(uint64_t i) { return static_cast<int>(150 + i % 100); }

void make_frame(uint64_t i, TrackFrame* f) {
  fill_random_frame(static_cast<uint32_t>(i), track_count(i), i % 2 == 0, f);
}

// Captures the sink's log lines (written on the sink's I/O thread and the test's).
struct LogLines {
  mutable std::mutex mutex;
  std::vector<std::string> lines;
  static void append(void* self, const char* line) {
    LogLines* log = static_cast<LogLines*>(self);
    std::lock_guard<std::mutex> lock(log->mutex);
    log->lines.emplace_back(line);
    std::fprintf(stderr, "[sink] %s\n", line);
  }
  int count(const std::string& needle) const {
    std::lock_guard<std::mutex> lock(mutex);
    int n = 0;
    for (const std::string& l : lines) n += l.find(needle) != std::string::npos;
    return n;
  }
};

SinkOptions test_options(LogLines* log) {
  SinkOptions o;
  o.max_clients = 4;
  o.queue_bytes = 256 * 1024;
  // Small kernel buffers so a stalled client runs out of room after a few hundred KB, not MBs.
  o.socket_send_buffer_bytes = 64 * 1024;
  // Stalled clients stay (and lose frames) unless a test is about eviction.
  o.evict_after_ms = 600 * 1000;
  o.log = &LogLines::append;
  o.log_context = log;
  return o;
}

std::unique_ptr<TcpSink> open_local_sink(const SinkOptions& options) {
  std::unique_ptr<TcpSink> sink;
  const Status s = TcpSink::open("tcp://127.0.0.1:0", "127.0.0.1", 0, options, &sink);
  EXPECT_TRUE(s.is_ok()) << s.message();
  return sink;
}

int connect_to(int port, int receive_buffer_bytes = 0) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  if (receive_buffer_bytes > 0) {
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
  }
  timeval timeout = {kReceiveTimeoutSeconds, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  sockaddr_in addr = {};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

std::string local_address(int fd) {
  sockaddr_in addr = {};
  socklen_t size = sizeof addr;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &size);
  return "127.0.0.1:" + std::to_string(ntohs(addr.sin_port));
}

const SinkClientStats* find_client(const SinkStats& stats, const std::string& peer) {
  for (int i = 0; i < stats.client_count; ++i) {
    if (peer == stats.clients[i].peer) return &stats.clients[i];
  }
  return nullptr;
}

// Reads binary frames from a socket on its own thread and checks each against make_frame().
class BinaryReader {
 public:
  BinaryReader(int fd, uint64_t frames_wanted, uint64_t first_frame = 0)
      : fd_(fd), wanted_(frames_wanted), next_(first_frame) {
    thread_ = std::thread([this] { run(); });
  }
  ~BinaryReader() { join(); }
  void join() {
    if (thread_.joinable()) thread_.join();
  }
  uint64_t frames() const { return frames_.load(); }
  bool done() const { return done_.load(); }
  std::string error() const { return done() ? error_ : "still running"; }

 private:
  void run() {
    std::vector<uint8_t> pending;
    TrackFrame got(kCapacity), expected(kCapacity);
    uint8_t chunk[16384];
    while (frames_ < wanted_) {
      const ssize_t n = recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) {
        error_ = n == 0 ? "connection closed early" : std::string("recv: ") + strerror(errno);
        break;
      }
      pending.insert(pending.end(), chunk, chunk + n);
      size_t offset = 0;
      for (;;) {
        size_t size = 0;
        BinaryDecodeError why;
        const Status s = decode_binary(pending.data() + offset, pending.size() - offset, &got,
                                       &size, &why);
        if (why == BinaryDecodeError::kTruncated) break;
        if (!s) {
          error_ = s.message();
          done_ = true;
          return;
        }
        make_frame(next_, &expected);
        if (got.frame != next_ || got.count != expected.count ||
            std::memcmp(&got.points[0], &expected.points[0],
                        sizeof(TrackedPoint) * static_cast<size_t>(got.count)) != 0) {
          error_ = "frame " + std::to_string(got.frame) + " differs from frame " +
                   std::to_string(next_) + " as sent";
          done_ = true;
          return;
        }
        ++next_;
        offset += size;
        ++frames_;
      }
      pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(offset));
    }
    done_ = true;
  }

  int fd_;
  uint64_t wanted_;
  uint64_t next_;
  std::atomic<uint64_t> frames_{0};
  std::atomic<bool> done_{false};
  std::string error_;
  std::thread thread_;
};

// Calls sink->flush() until `ready` or kWaitLimit; the flushes let queued bytes move while the
// test holds back the next frame.
bool wait_for(MatchSink* sink, const std::function<bool()>& ready) {
  const auto deadline = Clock::now() + kWaitLimit;
  while (!ready()) {
    if (Clock::now() > deadline) return false;
    sink->flush();
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

// Waits until the sink has accepted `accepted` connections in all (its own thread accepts them).
bool wait_for_accepted(const TcpSink& sink, uint64_t accepted) {
  const auto deadline = Clock::now() + kWaitLimit;
  while (sink.stats().clients_accepted < accepted) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

TEST(TcpSink, SigpipeIsStillFatalInThisBinary) {
  // If a send raised SIGPIPE, these tests would die instead of passing.
  struct sigaction current;
  ASSERT_EQ(sigaction(SIGPIPE, nullptr, &current), 0);
  EXPECT_EQ(current.sa_handler, SIG_DFL);
}

TEST(TcpSink, StalledClientLosesFramesWhileReadingClientGetsAll) {
  constexpr uint64_t kFrames = 1000;
  // The test keeps the reading client at most this many frames behind, well inside its queue, so
  // any loss on it would be the sink's fault. The stalled client gets no such help.
  constexpr uint64_t kMaxLag = 16;

  LogLines log;
  std::unique_ptr<TcpSink> sink = open_local_sink(test_options(&log));
  ASSERT_NE(sink, nullptr);
  const int stalled = connect_to(sink->port(), /*receive_buffer_bytes=*/4096);
  const int reading = connect_to(sink->port());
  ASSERT_GE(stalled, 0);
  ASSERT_GE(reading, 0);
  const std::string stalled_peer = local_address(stalled);
  const std::string reading_peer = local_address(reading);
  ASSERT_TRUE(wait_for_accepted(*sink, 2));
  BinaryReader reader(reading, kFrames);

  FrameEncoder encoder(StreamFormat::kBinary, kCapacity);
  TrackFrame f(kCapacity);
  Clock::duration slowest_write{0}, all_writes{0};
  size_t bytes = 0;
  for (uint64_t i = 0; i < kFrames; ++i) {
    make_frame(i, &f);
    ASSERT_TRUE(encoder.encode(f).is_ok());
    bytes += encoder.size();
    ASSERT_TRUE(wait_for(sink.get(),
                         [&] { return reader.done() || reader.frames() + kMaxLag >= i; }))
        << "reading client stuck at frame " << reader.frames();
    const auto start = Clock::now();
    const Status s = sink->write(encoder.data(), encoder.size());
    const auto took = Clock::now() - start;
    ASSERT_TRUE(s.is_ok()) << s.message();
    slowest_write = std::max(slowest_write, took);
    all_writes += took;
  }

  const SinkStats stats = sink->stats();
  const SinkClientStats* stalled_stats = find_client(stats, stalled_peer);
  const SinkClientStats* reading_stats = find_client(stats, reading_peer);
  ASSERT_NE(stalled_stats, nullptr);
  ASSERT_NE(reading_stats, nullptr);
  EXPECT_EQ(stats.frames_written, kFrames);
  EXPECT_EQ(reading_stats->frames_sent, kFrames);
  EXPECT_EQ(reading_stats->frames_dropped, 0u);
  EXPECT_GT(stalled_stats->frames_dropped, 0u);
  EXPECT_EQ(stalled_stats->frames_sent + stalled_stats->frames_dropped, kFrames);
  EXPECT_EQ(stats.frames_dropped, stalled_stats->frames_dropped);
  EXPECT_EQ(stats.frames_sent, kFrames + stalled_stats->frames_sent);
  EXPECT_LE(stalled_stats->queued_bytes, size_t{256 * 1024});

  EXPECT_TRUE(wait_for(sink.get(), [&] { return reader.done(); }));
  reader.join();
  EXPECT_EQ(reader.frames(), kFrames) << reader.error();
  EXPECT_EQ(reader.error(), "");

  const double slowest_ms = std::chrono::duration<double, std::milli>(slowest_write).count();
  const double total_ms = std::chrono::duration<double, std::milli>(all_writes).count();
  std::printf("%llu frames (%.1f MB): write() total %.1f ms, slowest %.3f ms; stalled client: "
              "%llu sent, %llu dropped\n",
              static_cast<unsigned long long>(kFrames), bytes / 1e6, total_ms, slowest_ms,
              static_cast<unsigned long long>(stalled_stats->frames_sent),
              static_cast<unsigned long long>(stalled_stats->frames_dropped));
  RecordProperty("write_total_ms", std::to_string(total_ms));
  RecordProperty("write_slowest_ms", std::to_string(slowest_ms));
  // Not a benchmark: a blocking send would take forever (the stalled client never reads), so any
  // bound catches it. One second per write is generous for a loaded CI machine.
  EXPECT_LT(slowest_ms, 1000.0);

  EXPECT_TRUE(sink->close().is_ok());
  close(stalled);
  close(reading);
}

TEST(TcpSink, ClientsThatDisconnectMidStreamAreDroppedWithoutError) {
  constexpr uint64_t kFrames = 1000;
  constexpr uint64_t kFramesBeforeLeaving = 50;
  constexpr uint64_t kResetAtFrame = 10;
  LogLines log;
  std::unique_ptr<TcpSink> sink = open_local_sink(test_options(&log));
  ASSERT_NE(sink, nullptr);

  // Client A reads 50 JSONL frames, then closes. Client B never reads and resets its connection.
  const int leaving = connect_to(sink->port());
  int resetting = connect_to(sink->port());
  ASSERT_GE(leaving, 0);
  ASSERT_GE(resetting, 0);
  ASSERT_TRUE(wait_for_accepted(*sink, 2));
  std::atomic<uint64_t> received{0};
  std::atomic<bool> left{false};
  std::string reader_error;
  std::thread reader([&] {
    std::string pending;
    TrackFrame got(kCapacity);
    char chunk[8192];
    while (received < kFramesBeforeLeaving) {
      const ssize_t n = recv(leaving, chunk, sizeof chunk, 0);
      if (n <= 0) {
        reader_error = "recv ended early";
        break;
      }
      pending.append(chunk, static_cast<size_t>(n));
      size_t end;
      while (received < kFramesBeforeLeaving && (end = pending.find('\n')) != std::string::npos) {
        const Status s = parse_jsonl(pending.data(), end, &got);
        if (!s || got.frame != received) {
          reader_error = s.is_ok() ? "frame out of order" : s.message();
        }
        pending.erase(0, end + 1);
        ++received;
      }
    }
    close(leaving);
    left = true;
  });

  FrameEncoder encoder(StreamFormat::kJsonl, kCapacity, JsonlOptions{true});
  TrackFrame f(kCapacity);
  Clock::duration slowest_write{0};
  for (uint64_t i = 0; i < kFrames; ++i) {
    if (i == kResetAtFrame) {
      const linger reset = {1, 0};  // close with RST instead of FIN
      setsockopt(resetting, SOL_SOCKET, SO_LINGER, &reset, sizeof reset);
      close(resetting);
      resetting = -1;
    }
    make_frame(i, &f);
    ASSERT_TRUE(encoder.encode(f).is_ok());
    ASSERT_TRUE(wait_for(sink.get(), [&] { return left || received + 16 >= i; }));
    const auto start = Clock::now();
    const Status s = sink->write(encoder.data(), encoder.size());
    slowest_write = std::max(slowest_write, Clock::now() - start);
    ASSERT_TRUE(s.is_ok()) << s.message();
  }
  reader.join();
  EXPECT_EQ(reader_error, "");
  EXPECT_EQ(received, kFramesBeforeLeaving);

  const SinkStats stats = sink->stats();
  EXPECT_EQ(stats.clients_accepted, 2u);
  EXPECT_EQ(stats.clients_disconnected, 2u);
  EXPECT_EQ(stats.client_count, 0);
  EXPECT_EQ(stats.frames_written, kFrames);
  EXPECT_EQ(log.count("client 1 ("), 2) << "connected + disconnected, logged once each";
  EXPECT_EQ(log.count("client 2 ("), 2);
  EXPECT_EQ(log.count("disconnected"), 2);
  EXPECT_LT(std::chrono::duration<double>(slowest_write).count(), 1.0);
  EXPECT_TRUE(sink->close().is_ok());
}

TEST(TcpSink, LateClientStartsOnAFrameBoundaryAndGetsTheRestOnClose) {
  LogLines log;
  std::unique_ptr<TcpSink> sink = open_local_sink(test_options(&log));
  ASSERT_NE(sink, nullptr);
  FrameEncoder encoder(StreamFormat::kBinary, kCapacity);
  TrackFrame f(kCapacity);
  auto write_frame = [&](uint64_t i) {
    make_frame(i, &f);
    ASSERT_TRUE(encoder.encode(f).is_ok());
    ASSERT_TRUE(sink->write(encoder.data(), encoder.size()).is_ok());
  };
  for (uint64_t i = 0; i < 20; ++i) write_frame(i);  // nobody listening: fine
  EXPECT_EQ(sink->stats().frames_sent, 0u);

  const int late = connect_to(sink->port());
  ASSERT_GE(late, 0);
  ASSERT_TRUE(wait_for_accepted(*sink, 1));
  BinaryReader reader(late, 40, /*first_frame=*/20);
  for (uint64_t i = 20; i < 60; ++i) write_frame(i);
  EXPECT_TRUE(sink->close().is_ok());  // lingers until the reader has the queued frames
  reader.join();
  EXPECT_EQ(reader.frames(), 40u) << reader.error();
  close(late);
}

TEST(TcpSink, ANewClientBeyondTheLimitTakesTheSlotOfTheOldest) {
  LogLines log;
  SinkOptions options = test_options(&log);
  options.max_clients = 1;
  std::unique_ptr<TcpSink> sink = open_local_sink(options);
  ASSERT_NE(sink, nullptr);
  const int first = connect_to(sink->port());
  ASSERT_GE(first, 0);
  ASSERT_TRUE(wait_for_accepted(*sink, 1));
  const int second = connect_to(sink->port());
  ASSERT_GE(second, 0);
  ASSERT_TRUE(wait_for_accepted(*sink, 2));
  const SinkStats stats = sink->stats();
  EXPECT_EQ(stats.client_count, 1);
  EXPECT_EQ(stats.clients_evicted, 1u);
  EXPECT_EQ(stats.clients_displaced, 1u);
  EXPECT_EQ(log.count("client 1 (" + local_address(first) + ") evicted (all 1 slots busy"), 1);
  char byte;
  EXPECT_EQ(recv(first, &byte, 1, 0), 0) << "the evicted client sees the connection closed";
  ASSERT_EQ(stats.client_count, 1);
  EXPECT_EQ(std::string(stats.clients[0].peer), local_address(second));
  close(first);
  close(second);
}

// Writes one frame every `period` on its own thread until stopped: a live pipeline at some FPS.
class PacedWriter {
 public:
  PacedWriter(TcpSink* sink, std::chrono::milliseconds period) : sink_(sink), period_(period) {
    thread_ = std::thread([this] { run(); });
  }
  ~PacedWriter() {
    stop_ = true;
    thread_.join();
  }

 private:
  void run() {
    FrameEncoder encoder(StreamFormat::kBinary, kCapacity);
    TrackFrame f(kCapacity);
    for (uint64_t i = 0; !stop_; ++i) {
      make_frame(i, &f);
      if (!encoder.encode(f).is_ok() || !sink_->write(encoder.data(), encoder.size()).is_ok()) return;
      std::this_thread::sleep_for(period_);
    }
  }
  TcpSink* sink_;
  std::chrono::milliseconds period_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Seconds from connect() until the first whole frame arrives (or -1 after kReceiveTimeout).
double seconds_to_first_frame(int port) {
  const auto start = Clock::now();
  const int fd = connect_to(port);
  if (fd < 0) return -1;
  std::vector<uint8_t> pending;
  TrackFrame got(kCapacity);
  uint8_t chunk[16384];
  double seconds = -1;
  for (;;) {
    const ssize_t n = recv(fd, chunk, sizeof chunk, 0);
    if (n <= 0) break;
    pending.insert(pending.end(), chunk, chunk + n);
    size_t size = 0;
    BinaryDecodeError why;
    const Status s = decode_binary(pending.data(), pending.size(), &got, &size, &why);
    if (why == BinaryDecodeError::kTruncated) continue;
    if (s) seconds = std::chrono::duration<double>(Clock::now() - start).count();
    break;
  }
  close(fd);
  return seconds;
}

// The lock-out of issue 14: as many connections as the limit that never read. A reader arriving
// later is served within 2 s, at 1 FPS (too slow for the idle ones to fall behind) and at 30 FPS.
void expect_reader_served_despite_idle_clients(int period_ms) {
  LogLines log;
  SinkOptions options = test_options(&log);
  options.max_clients = 2;
  std::unique_ptr<TcpSink> sink = open_local_sink(options);
  ASSERT_NE(sink, nullptr);
  PacedWriter writer(sink.get(), std::chrono::milliseconds(period_ms));
  std::vector<int> idle;
  for (int i = 0; i < options.max_clients; ++i) idle.push_back(connect_to(sink->port()));
  ASSERT_TRUE(wait_for_accepted(*sink, idle.size()));
  for (int round = 0; round < 2; ++round) {  // twice: the reader's slot is no one's for good
    if (round > 0) {  // the slots full of idle connections again
      idle.push_back(connect_to(sink->port()));
      ASSERT_TRUE(wait_for_accepted(*sink, idle.size() + 1));
    }
    const double seconds = seconds_to_first_frame(sink->port());
    EXPECT_GE(seconds, 0.0) << "round " << round << ": no frame reached the reader";
    EXPECT_LT(seconds, 2.0) << "round " << round;
    std::printf("%d ms per frame, round %d: first frame after %.3f s\n", period_ms, round, seconds);
  }
  EXPECT_GE(sink->stats().clients_displaced, 2u);
  for (int fd : idle) close(fd);
}

TEST(TcpSink, IdleConnectionsCannotLockOutAReaderAt1Fps) { expect_reader_served_despite_idle_clients(1000); }
TEST(TcpSink, IdleConnectionsCannotLockOutAReaderAt30Fps) { expect_reader_served_despite_idle_clients(33); }

TEST(TcpSink, AClientThatStopsReadingIsEvicted) {
  LogLines log;
  SinkOptions options = test_options(&log);
  options.evict_after_ms = 300;
  options.queue_bytes = 64 * 1024;
  std::unique_ptr<TcpSink> sink = open_local_sink(options);
  ASSERT_NE(sink, nullptr);
  const int stalled = connect_to(sink->port(), /*receive_buffer_bytes=*/4096);
  ASSERT_GE(stalled, 0);
  ASSERT_TRUE(wait_for_accepted(*sink, 1));
  // Frames until the kernel's buffers and the queue are full and the bytes stop moving.
  const std::vector<uint8_t> frame(8192, 0);
  const auto deadline = Clock::now() + kWaitLimit;
  while (sink->stats().clients_evicted == 0 && Clock::now() < deadline) {
    ASSERT_TRUE(sink->write(frame.data(), frame.size()).is_ok());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const SinkStats stats = sink->stats();
  EXPECT_EQ(stats.clients_evicted, 1u);
  EXPECT_EQ(stats.clients_displaced, 0u);
  EXPECT_EQ(stats.client_count, 0);
  EXPECT_GT(stats.frames_dropped, 0u) << "it lost frames before it was evicted";
  EXPECT_EQ(log.count("evicted (fell behind"), 1);
  close(stalled);
}

int open_descriptors() {
  int n = 0;
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) return -1;
  while (const dirent* entry = readdir(dir)) n += entry->d_name[0] != '.';
  closedir(dir);
  return n;
}

TEST(TcpSink, ConnectDisconnectCyclesLeaveNoDescriptorBehind) {
  constexpr int kCycles = 1000;
  LogLines log;
  SinkOptions options = test_options(&log);
  options.log = [](void*, const char*) {};  // 2000 lines of nothing new
  std::unique_ptr<TcpSink> sink = open_local_sink(options);
  ASSERT_NE(sink, nullptr);
  PacedWriter writer(sink.get(), std::chrono::milliseconds(5));
  const int before = open_descriptors();
  const auto start = Clock::now();
  for (int i = 0; i < kCycles; ++i) {
    const int fd = connect_to(sink->port());
    ASSERT_GE(fd, 0) << "cycle " << i;
    if (i % 2 == 1) {
      const linger reset = {1, 0};  // half of them reset instead of closing
      setsockopt(fd, SOL_SOCKET, SO_LINGER, &reset, sizeof reset);
    }
    close(fd);
  }
  std::printf("%d cycles took %.2f s\n", kCycles, std::chrono::duration<double>(Clock::now() - start).count());
  // Every client is seen and gone (closed by the peer, reset, or made room for the next).
  const auto deadline = Clock::now() + kWaitLimit;
  auto settled = [&] {
    const SinkStats s = sink->stats();
    return s.clients_accepted == kCycles && s.client_count == 0;
  };
  while (!settled() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const SinkStats stats = sink->stats();
  EXPECT_EQ(stats.clients_accepted, uint64_t{kCycles});
  EXPECT_EQ(stats.client_count, 0);
  EXPECT_EQ(stats.clients_disconnected + stats.clients_evicted, uint64_t{kCycles});
  EXPECT_EQ(open_descriptors(), before);
}

TEST(TcpSink, FrameLargerThanTheQueueIsDroppedAndLoggedOnce) {
  LogLines log;
  SinkOptions options = test_options(&log);
  options.queue_bytes = 1000;
  std::unique_ptr<TcpSink> sink = open_local_sink(options);
  ASSERT_NE(sink, nullptr);
  const int client = connect_to(sink->port());
  ASSERT_GE(client, 0);
  ASSERT_TRUE(wait_for_accepted(*sink, 1));
  const std::vector<uint8_t> big(5000, 0);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(sink->write(big.data(), big.size()).is_ok());
  const SinkStats stats = sink->stats();
  ASSERT_EQ(stats.client_count, 1);
  EXPECT_EQ(stats.clients[0].frames_dropped, 3u);
  EXPECT_EQ(log.count("exceeds the client queue"), 1);
  close(client);
}

}  // namespace
}  // namespace xfeat::stream
