// Streaming must not touch the heap per frame: encoding (both formats) and writing to a file and
// to a TCP sink with a reading and a stalled client (so sends, queueing and drops all happen).
// This binary replaces the allocation functions with counting versions
// (tests/support/allocation_counter.h). Expected count in steady state: 0.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "platform/stream/frame_encoder.h"
#include "xfeat/open_sink.h"
#include "platform/stream/tcp_sink.h"
#include "tests/stream/random_frames.h"
#include "tests/support/allocation_counter.h"

namespace xfeat::stream {
namespace {

using xfeat::testing::AllocationCounter;

constexpr int kCapacity = 1024;
constexpr int kFrames = 300;

int connect_to(int port, int receive_buffer_bytes) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (receive_buffer_bytes > 0) {
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
  }
  timeval timeout = {2, 0};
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

void quiet(void*, const char*) {}

TEST(StreamNoAllocation, EncodingAndWritingDoNotAllocatePerFrame) {
  SinkOptions options;
  options.queue_bytes = 512 * 1024;
  options.socket_send_buffer_bytes = 64 * 1024;
  options.log = &quiet;
  std::unique_ptr<TcpSink> tcp;
  ASSERT_TRUE(TcpSink::open("tcp://127.0.0.1:0", "127.0.0.1", 0, options, &tcp).is_ok());
  const std::string path =
      ::testing::TempDir() + "xfeat_stream_noalloc_" + std::to_string(getpid());
  std::unique_ptr<MatchSink> file;
  ASSERT_TRUE(open_sink(path.c_str(), options, &file).is_ok());

  const int stalled = connect_to(tcp->port(), 4096);
  const int reading = connect_to(tcp->port(), 0);
  ASSERT_GE(stalled, 0);
  ASSERT_GE(reading, 0);
  // Reads and discards into a stack buffer: it must not allocate either while counting.
  std::atomic<bool> stop{false};
  std::thread reader([&] {
    char chunk[65536];
    while (!stop && recv(reading, chunk, sizeof chunk, 0) > 0) {
    }
  });

  FrameEncoder jsonl(StreamFormat::kJsonl, kCapacity, JsonlOptions{true});
  FrameEncoder binary(StreamFormat::kBinary, kCapacity);
  std::unique_ptr<TrackFrame> f(new TrackFrame(kCapacity));
  testing::fill_random_frame(1, kCapacity, true, f.get());
  // Warm-up: the first write accepts both clients (and logs them).
  ASSERT_TRUE(binary.encode(*f).is_ok());
  ASSERT_TRUE(tcp->write(binary.data(), binary.size()).is_ok());

  ASSERT_EQ(AllocationCounter::probe(), 2) << "allocation counting does not work in this binary";

  bool all_ok = true;
  AllocationCounter::start();
  for (int i = 0; i < kFrames; ++i) {
    f->frame = static_cast<uint64_t>(i);
    f->count = (i * 97) % (kCapacity + 1);
    f->has_homography = i % 2 == 0;
    all_ok &= jsonl.encode(*f).is_ok();
    all_ok &= file->write(jsonl.data(), jsonl.size()).is_ok();
    all_ok &= binary.encode(*f).is_ok();
    all_ok &= tcp->write(binary.data(), binary.size()).is_ok();
    all_ok &= tcp->flush().is_ok();
    (void)tcp->stats();
  }
  AllocationCounter::stop();

  EXPECT_TRUE(all_ok);
  EXPECT_EQ(AllocationCounter::count(), 0);
  const SinkStats stats = tcp->stats();
  EXPECT_GT(stats.frames_dropped, 0u) << "the stalled client should have lost frames";
  std::printf("tcp: %llu sent, %llu dropped over %d frames\n",
              static_cast<unsigned long long>(stats.frames_sent),
              static_cast<unsigned long long>(stats.frames_dropped), kFrames);

  tcp->close();
  stop = true;
  shutdown(reading, SHUT_RDWR);
  reader.join();
  close(reading);
  close(stalled);
  file->close();
  std::remove(path.c_str());
}

}  // namespace
}  // namespace xfeat::stream
