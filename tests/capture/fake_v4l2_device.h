// A scripted V4L2 kernel behind the V4l2Device seam. Each FakeV4l2Node is one /dev/videoN with
// its capabilities, formats and sizes; streaming hands out mmap buffers in queue order filled
// with test_frames.h frames. A script of events makes poll/DQBUF misbehave on cue (EINTR,
// EAGAIN, timeouts, ENODEV, corrupt frames), and the node records what the driver saw, so tests
// can check buffer cycling and that a failed start released everything.
//
// Steady-state streaming does not allocate (fixed rings, reserved logs), so the no-allocation
// test can use it.
#pragma once

#include <linux/videodev2.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "platform/capture/v4l2_device.h"

namespace xfeat::capture::testing {

enum class FakeEvent {
  kFrame,        // DQBUF returns the oldest queued buffer, filled
  kCorruptFrame, // ... with V4L2_BUF_FLAG_ERROR set
  kPollEintr,    // poll fails with EINTR
  kPollTimeout,  // poll returns 0
  kDqbufEagain,  // poll says readable, DQBUF fails with EAGAIN
  kDqbufEintr,   // DQBUF fails with EINTR
  kUnplug,       // the device is gone: poll POLLERR, every later ioctl ENODEV
};

struct FakeFormat {
  uint32_t fourcc;
  const char* description;
  std::vector<std::pair<int, int>> sizes;  // discrete; empty = any size (driver takes the request)
};

struct FakeV4l2Node {
  std::string path = "/dev/video0";
  int open_errno = 0;  // open() fails with this when nonzero
  std::string card = "Fake Camera";
  std::string driver = "fakecam";
  std::string bus_info = "usb-fake-1";
  uint32_t caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  std::vector<FakeFormat> formats;
  int row_padding = 0;           // extra bytes per row (bytesperline > width * bpp)
  uint32_t max_buffers = 32;     // REQBUFS grants at most this many
  bool frame_rate_settable = true;
  int fail_streamon_errno = 0;   // STREAMON fails with this when nonzero
  std::vector<FakeEvent> script;  // consumed in order; when exhausted every DQBUF is a frame

  // --- what happened (read by tests) ---
  int open_count = 0, close_count = 0;
  int mapped = 0;               // currently mapped buffers
  bool streaming = false;
  uint32_t width = 0, height = 0, fourcc = 0, bytesperline = 0, sizeimage = 0;
  uint32_t fps_denominator = 30;
  uint32_t buffers_allocated = 0;
  uint64_t frames_delivered = 0;
  std::vector<uint32_t> dequeued;  // buffer indices in DQBUF order (reserved; capped at capacity)
  std::vector<uint32_t> queued;    // buffer indices in QBUF order

  // --- internal ---
  size_t script_pos = 0;
  bool unplugged = false;
  std::vector<std::vector<uint8_t>> memory;
  std::vector<bool> in_queue;
  std::vector<uint32_t> ring;  // queued buffers, FIFO
  size_t ring_head = 0, ring_count = 0;
};

class FakeV4l2Device final : public V4l2Device {
 public:
  FakeV4l2Device();
  FakeV4l2Node& add_node(const std::string& path);
  FakeV4l2Node& node(size_t i) { return *nodes_[i]; }

  int open(const char* path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* arg) override;
  void* mmap(size_t length, int prot, int flags, int fd, off_t offset) override;
  int munmap(void* address, size_t length) override;
  int poll(pollfd* fds, nfds_t count, int timeout_ms) override;
  Status list_video_nodes(std::vector<std::string>* paths) override;

  int open_fds() const;

 private:
  static constexpr int kFirstFd = 100;
  static constexpr off_t kOffsetStep = 1 << 20;  // QUERYBUF m.offset = index * step

  FakeV4l2Node* node_for(int fd);
  int handle(FakeV4l2Node& n, unsigned long request, void* arg);
  FakeEvent peek(FakeV4l2Node& n) const;
  void fill_buffer(FakeV4l2Node& n, uint32_t index);

  std::vector<std::unique_ptr<FakeV4l2Node>> nodes_;
  std::vector<int> fd_node_;  // fd - kFirstFd -> node index, -1 when closed
};

}  // namespace xfeat::capture::testing
