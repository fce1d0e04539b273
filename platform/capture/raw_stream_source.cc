#include "platform/capture/raw_stream_source.h"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

#include "platform/capture/monotonic_clock.h"
#include "platform/capture/source_error.h"
#include "platform/capture/wait_interrupt.h"

namespace xfeat::capture {

RawStreamSource::RawStreamSource(std::string path, int width, int height, PixelFormat format, int frame_w,
                                 int frame_h, FitMode fit)
    : path_(std::move(path)),
      width_(width),
      height_(height),
      format_(format),
      frame_w_(frame_w),
      frame_h_(frame_h),
      fit_(fit),
      name_("raw:" + path_),
      description_(name_) {}

RawStreamSource::~RawStreamSource() { stop(); }

Status RawStreamSource::start() {
  stop();
  failure_ = Status::ok();
  ended_ = false;
  frames_read_ = 0;
  raw_filled_ = 0;
  Status s = packed_frame_layout(format_, width_, height_, &layout_);
  if (s) s = converter_.configure(layout_, frame_w_, frame_h_, fit_);
  if (!s) return source_error(name_.c_str(), "%s", s.message());
  if (path_ == kStdin) {
    fd_ = STDIN_FILENO;
    owns_fd_ = false;
  } else {
    fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) {
      fd_ = -1;
      return source_error(name_.c_str(), "cannot open %s: %s", path_.c_str(), std::strerror(errno));
    }
    owns_fd_ = true;
  }
  raw_.assign(layout_.frame_bytes, 0);
  frame_.width = frame_w_;
  frame_.height = frame_h_;
  frame_.pixels.assign(static_cast<size_t>(frame_w_) * frame_h_, 0);
  char text[160];
  std::snprintf(text, sizeof text, " %dx%d %s (%zu bytes/frame) -> %dx%d %s", width_, height_,
                pixel_format_name(format_), layout_.frame_bytes, frame_w_, frame_h_, fit_mode_name(fit_));
  description_ = name_ + text;
  return Status::ok();
}

Status RawStreamSource::next(CapturedFrame* out, int timeout_ms) {
  if (!failure_) return failure_;
  if (fd_ < 0) return source_error(name_.c_str(), "next() before a successful start()");
  if (ended_) {
    *out = CapturedFrame{};
    out->end_of_stream = true;
    return Status::ok();
  }
  const int64_t deadline_us = timeout_ms < 0 ? 0 : monotonic_us() + static_cast<int64_t>(timeout_ms) * 1000;
  while (raw_filled_ < raw_.size()) {
    // Pipes can stall; regular files are always readable, so poll() costs nothing there.
    int wait_ms = -1;
    if (timeout_ms >= 0) {
      const int64_t left_us = deadline_us - monotonic_us();
      wait_ms = left_us <= 0 ? 0 : static_cast<int>((left_us + 999) / 1000);
    }
    // A requested stop (SIGINT/SIGTERM) ends the wait like the end of the input.
    pollfd p[2] = {{fd_, POLLIN, 0}, {wait_interrupt_fd(), POLLIN, 0}};
    const int ready = waits_interrupted() ? 0 : ::poll(p, p[1].fd >= 0 ? 2 : 1, wait_ms);
    if (waits_interrupted()) {
      *out = CapturedFrame{};
      out->end_of_stream = true;
      return Status::ok();
    }
    if (ready < 0) {
      if (errno == EINTR) continue;
      return failure_ = source_error(name_.c_str(), "poll failed: %s", std::strerror(errno));
    }
    if (ready == 0) {
      // The partial frame is kept: calling next() again continues it.
      return source_error(name_.c_str(), "no frame within %d ms (timed out; %zu of %zu bytes of frame %llu)",
                          timeout_ms, raw_filled_, raw_.size(), static_cast<unsigned long long>(frames_read_));
    }
    const ssize_t n = ::read(fd_, raw_.data() + raw_filled_, raw_.size() - raw_filled_);
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      return failure_ = source_error(name_.c_str(), "read failed: %s", std::strerror(errno));
    }
    if (n == 0) {  // end of input
      if (raw_filled_ == 0) {
        ended_ = true;
        *out = CapturedFrame{};
        out->end_of_stream = true;
        return Status::ok();
      }
      return failure_ = source_error(name_.c_str(),
                                     "input ends mid-frame: frame %llu has %zu of %zu bytes (wrong size or format?)",
                                     static_cast<unsigned long long>(frames_read_), raw_filled_, raw_.size());
    }
    raw_filled_ += static_cast<size_t>(n);
  }
  raw_filled_ = 0;
  Status s = converter_.convert(raw_.data(), raw_.size(), frame_.pixels.data(), frame_w_);
  if (!s) return failure_ = source_error(name_.c_str(), "%s", s.message());
  out->image = image::view_of(frame_);
  out->t_capture_us = monotonic_us();
  out->sequence = frames_read_++;
  out->source = converter_.geometry();
  out->end_of_stream = false;
  return Status::ok();
}

void RawStreamSource::stop() {
  if (fd_ >= 0 && owns_fd_) ::close(fd_);
  fd_ = -1;
  owns_fd_ = false;
  description_ = name_;
}

}  // namespace xfeat::capture
