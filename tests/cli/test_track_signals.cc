// SIGTERM and SIGINT during `xfeat track`, with the stream going to a file, to a pipe and to a TCP
// client: the run ends with exit status 0, prints "stopped by SIG..." and the summary, and the
// stream ends on a whole frame (it parses to its last byte, JSON Lines and binary). The frames
// come from a raw pipe the test feeds and never closes, so only the signal can end the run; the
// signal is sent once the sink has output, and every wait is for an event with a deadline.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "tests/cli/child_process.h"
#include "tests/cli/stream_frames.h"
#include "tests/cli/track_runs.h"
#include "tests/support/emulation.h"
#include "tests/support/run_command.h"

namespace xfeat {
namespace {

using testing::Clock;

constexpr int kWidth = 160, kHeight = 120;  // raw GREY frames, resized by xfeat to its graph size
// Under emulation a frame takes seconds, and the machine may be busy: the limit grows with it.
const auto kChildLimit = std::chrono::seconds(testing::frames_for_run(120, 900));

// Writes textured GREY frames into `fd` until stopped or the reader is gone (EPIPE).
class FrameFeeder {
 public:
  explicit FrameFeeder(int fd) : fd_(fd) {
    thread_ = std::thread([this] { run(); });
  }
  ~FrameFeeder() {
    stop_ = true;
    ::close(fd_);  // unblocks a write in progress only once the reader is gone; the child is
    thread_.join();  // stopped (or killed) before this runs
  }

 private:
  void run() {
    std::vector<uint8_t> frame(static_cast<size_t>(kWidth) * kHeight);
    for (uint32_t i = 0; !stop_; ++i) {
      for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
          const uint32_t v = (static_cast<uint32_t>(x + 2 * i) * 2654435761u) ^ (static_cast<uint32_t>(y) * 40503u);
          frame[static_cast<size_t>(y) * kWidth + x] = static_cast<uint8_t>(v >> 24);
        }
      for (size_t done = 0; done < frame.size() && !stop_;) {
        const ssize_t n = ::write(fd_, frame.data() + done, frame.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return;  // EPIPE: the child has ended
        done += static_cast<size_t>(n);
      }
    }
  }
  int fd_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// What a reader got so far, shared with the test's thread.
class Received {
 public:
  void append(const char* data, size_t n) {
    std::lock_guard<std::mutex> lock(mutex_);
    bytes_.append(data, n);
  }
  std::string bytes() {
    std::lock_guard<std::mutex> lock(mutex_);
    return bytes_;
  }

 private:
  std::mutex mutex_;
  std::string bytes_;
};

enum class Sink { kFile, kPipe, kTcp };

struct SignalRun {
  int exit_code = -1;
  bool killed = false;
  bool signalled = false;  // the sink had output and the signal was sent
  std::string err, stream;
};

// `xfeat track --source raw:-:... --out SINK` fed by the test; `signal` once output arrived.
SignalRun run_and_signal(Sink sink, int signal, bool binary) {
  ::signal(SIGPIPE, SIG_IGN);  // the feeder's writes after the child's end fail with EPIPE instead
  SignalRun run;
  const std::string dir = testing::make_temp_dir("track_signal");
  const std::string err_path = dir + "/stderr", file_path = dir + (binary ? "/out.bin" : "/out.jsonl");
  int in[2], out[2] = {-1, -1};
  if (::pipe2(in, O_CLOEXEC) != 0) return run;
  if (sink == Sink::kPipe && ::pipe2(out, O_CLOEXEC) != 0) return run;
  const std::string target = sink == Sink::kFile ? file_path : sink == Sink::kPipe ? "-" : "tcp://127.0.0.1:0";
  std::vector<std::string> argv = {testing::kXfeat, "track", "--source",
                                   "raw:-:" + std::to_string(kWidth) + "x" + std::to_string(kHeight) + ":GREY",
                                   "--out", target, "--quiet", "--source-timeout", "100000"};
  if (binary) argv.insert(argv.end(), {"--format", "bin"});
  const pid_t pid = testing::spawn(argv, err_path, in[0], out[1]);
  ::close(in[0]);
  if (out[1] >= 0) ::close(out[1]);
  if (pid < 0) return run;
  const auto deadline = Clock::now() + kChildLimit;
  FrameFeeder feeder(in[1]);

  Received received;
  auto keep = [&](const char* bytes, size_t n) { received.append(bytes, n); };
  std::thread reader;
  if (sink == Sink::kPipe) {
    reader = std::thread([&] {
      testing::receive_until_closed(out[0], deadline, keep);
      ::close(out[0]);
    });
  } else if (sink == Sink::kTcp) {
    // The sink names its port (the kernel's choice) on stderr once it listens.
    const std::regex listening("tcp://127\\.0\\.0\\.1:([0-9]+): listening");
    std::smatch m;
    std::string err;
    testing::wait_until([&] { return std::regex_search(err = testing::slurp(err_path), m, listening); }, deadline);
    const int fd = m.empty() ? -1 : testing::connect_loopback(std::stoi(m[1]), 0);
    if (fd >= 0) {
      reader = std::thread([&, fd] {
        testing::receive_until_closed(fd, deadline, keep);
        ::close(fd);
      });
    }
  }
  run.signalled = testing::wait_until(
      [&] { return sink == Sink::kFile ? !testing::slurp(file_path).empty() : !received.bytes().empty(); }, deadline);
  if (run.signalled) ::kill(pid, signal);
  run.exit_code = testing::wait_child(pid, deadline, &run.killed);
  if (reader.joinable()) reader.join();
  run.err = testing::slurp(err_path);
  run.stream = sink == Sink::kFile ? testing::slurp(file_path) : received.bytes();
  return run;
}

void expect_clean_stop(Sink sink, int signal, bool binary) {
  const SignalRun run = run_and_signal(sink, signal, binary);
  ASSERT_TRUE(run.signalled) << "no output before the deadline: " << run.err;
  ASSERT_FALSE(run.killed) << "xfeat track did not stop (killed after " << kChildLimit.count() << " s): " << run.err;
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const std::string name = signal == SIGINT ? "SIGINT" : "SIGTERM";
  EXPECT_NE(run.err.find("xfeat track: stopped by " + name), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(" frames in "), std::string::npos) << "the summary: " << run.err;
  // Whole frames to the last byte: the parsers refuse a cut-off last frame.
  std::vector<testing::StreamFrame> frames;
  std::string error;
  const bool parsed = binary ? testing::decode_binary_stream(run.stream, &frames, &error)
                             : testing::parse_jsonl_stream(run.stream, &frames, &error);
  EXPECT_TRUE(parsed) << error << " (" << run.stream.size() << " bytes)";
  EXPECT_FALSE(frames.empty());
  for (size_t i = 1; i < frames.size(); ++i) EXPECT_EQ(frames[i].frame, frames[i - 1].frame + 1);
  // The summary counts what the sink took: every frame of a file or a pipe, and the TCP client's.
  const std::regex sent("sink [^ ]+: ([0-9]+) frames sent");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(run.err, m, sent)) << run.err;
  EXPECT_EQ(std::stoull(m[1]), frames.size()) << run.err;
  std::printf("%s to %s (%s): %zu whole frames, %zu bytes\n", name.c_str(),
              sink == Sink::kFile ? "a file" : sink == Sink::kPipe ? "a pipe" : "TCP", binary ? "binary" : "jsonl",
              frames.size(), run.stream.size());
}

TEST(TrackSignals, SigtermToAFileStopsCleanly) { expect_clean_stop(Sink::kFile, SIGTERM, false); }
TEST(TrackSignals, SigintToAFileStopsCleanly) { expect_clean_stop(Sink::kFile, SIGINT, true); }
TEST(TrackSignals, SigtermToAPipeStopsCleanly) { expect_clean_stop(Sink::kPipe, SIGTERM, true); }
TEST(TrackSignals, SigintToAPipeStopsCleanly) { expect_clean_stop(Sink::kPipe, SIGINT, false); }
TEST(TrackSignals, SigtermToTcpStopsCleanly) { expect_clean_stop(Sink::kTcp, SIGTERM, false); }
TEST(TrackSignals, SigintToTcpStopsCleanly) { expect_clean_stop(Sink::kTcp, SIGINT, true); }

}  // namespace
}  // namespace xfeat
