#include "platform/capture/v4l2_source.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <utility>

#include "platform/capture/monotonic_clock.h"
#include "platform/capture/v4l2_format_choice.h"
#include "platform/capture/v4l2_query.h"

namespace xfeat::capture {

V4l2Source::V4l2Source(V4l2Device& device, V4l2SourceConfig config)
    : device_(device), config_(std::move(config)), name_("v4l2:" + config_.path), description_(name_) {}

V4l2Source::~V4l2Source() { stop(); }

Status V4l2Source::error(const char* format, ...) const {
  char reason[200];
  va_list args;
  va_start(args, format);
  std::vsnprintf(reason, sizeof reason, format, args);
  va_end(args);
  return Status::error("%s: %s", name_.c_str(), reason);
}

Status V4l2Source::start() {
  stop();
  failure_ = Status::ok();
  corrupt_frames_ = 0;
  Status s = open_device();
  if (s) s = negotiate_format();
  if (s) {
    negotiate_frame_rate();
    s = map_buffers();
  }
  if (s) s = start_streaming();
  if (!s) {
    stop();  // unwind whatever part of the start succeeded
    return s;
  }
  frame_.width = config_.frame_w;
  frame_.height = config_.frame_h;
  frame_.pixels.assign(static_cast<size_t>(config_.frame_w) * config_.frame_h, 0);

  char fps_text[48];
  if (fps_ > 0) {
    std::snprintf(fps_text, sizeof fps_text, "%.4g fps", fps_);
  } else {
    std::snprintf(fps_text, sizeof fps_text, "driver frame rate");
  }
  char text[384];
  std::snprintf(text, sizeof text, "%s (%s, %s) %dx%d %s %s%s, %d buffers -> %dx%d %s", name_.c_str(),
                driver_.c_str(), card_.c_str(), layout_.width, layout_.height, pixel_format_name(layout_.format),
                fps_text, (config_.fps > 0 && !fps_settable_) ? " (rate not settable)" : "",
                static_cast<int>(buffers_.size()), config_.frame_w, config_.frame_h, fit_mode_name(config_.fit));
  description_ = text;
  return Status::ok();
}

Status V4l2Source::open_device() {
  if (config_.frame_w <= 0 || config_.frame_h <= 0) {
    return error("frame size %dx%d is not positive", config_.frame_w, config_.frame_h);
  }
  // Non-blocking: waiting happens in poll(), where it can time out.
  fd_ = device_.open(config_.path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int err = errno;
    fd_ = -1;
    const char* hint = err == ENOENT   ? " (no such device; `xfeat devices` lists the cameras present)"
                       : err == EACCES ? " (add the user to the 'video' group)"
                       : err == EBUSY  ? " (another program is using the camera)"
                                       : "";
    return error("cannot open %s: %s%s", config_.path.c_str(), std::strerror(err), hint);
  }
  V4l2Identity id;
  Status s = query_identity(device_, fd_, config_.path.c_str(), &id);
  if (!s) return error("%s", s.message());
  card_ = id.card;
  driver_ = id.driver;
  if (!can_capture(id.caps)) {
    if (id.caps & V4L2_CAP_VIDEO_CAPTURE_MPLANE) {
      return error("'%s' (%s) is a multi-planar capture device, which is not supported", card_.c_str(),
                   driver_.c_str());
    }
    return error("'%s' (%s) is not a video capture device (capabilities: %s)", card_.c_str(), driver_.c_str(),
                 capability_names(id.caps).c_str());
  }
  if (!can_stream(id.caps)) {
    return error("'%s' (%s) does not support streaming (mmap) I/O", card_.c_str(), driver_.c_str());
  }
  return Status::ok();
}

Status V4l2Source::negotiate_format() {
  std::vector<V4l2Format> formats;
  Status s = enumerate_formats(device_, fd_, &formats);
  if (!s) return error("%s", s.message());
  PixelFormat chosen = PixelFormat::kGrey;
  const int index = choose_capture_format(formats, &chosen);
  if (index < 0) {
    return error("no format convertible to grey; the device offers %s (xfeat needs GREY, YUYV, UYVY or NV12)",
                 format_names(formats).c_str());
  }
  int want_w = config_.capture_w, want_h = config_.capture_h;
  if (want_w <= 0 || want_h <= 0) {
    choose_capture_size(formats[index].sizes, config_.frame_w, config_.frame_h, &want_w, &want_h);
  }

  v4l2_format fmt;
  std::memset(&fmt, 0, sizeof fmt);
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<uint32_t>(want_w);
  fmt.fmt.pix.height = static_cast<uint32_t>(want_h);
  fmt.fmt.pix.pixelformat = pixel_format_fourcc(chosen);
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (v4l2_ioctl(device_, fd_, VIDIOC_S_FMT, &fmt) != 0) {
    const int err = errno;
    return error("VIDIOC_S_FMT %dx%d %s failed: %s%s", want_w, want_h, pixel_format_name(chosen),
                 std::strerror(err), err == EBUSY ? " (another program is using the camera)" : "");
  }
  // The driver adjusts to what it can do; take its answer, but it must still be a luma format.
  PixelFormat granted;
  if (!fourcc_to_pixel_format(fmt.fmt.pix.pixelformat, &granted)) {
    return error("asked for %s, the driver set %s, which cannot be converted to grey", pixel_format_name(chosen),
                 fourcc_text(fmt.fmt.pix.pixelformat).text);
  }
  s = packed_frame_layout(granted, static_cast<int>(fmt.fmt.pix.width), static_cast<int>(fmt.fmt.pix.height),
                          &layout_);
  if (!s) return error("driver set an unusable format: %s", s.message());
  // Drivers may pad rows; bytesperline 0 means "packed" in some old drivers.
  if (static_cast<int>(fmt.fmt.pix.bytesperline) > layout_.stride_bytes) {
    layout_.stride_bytes = static_cast<int>(fmt.fmt.pix.bytesperline);
  }
  if (fmt.fmt.pix.sizeimage > layout_.frame_bytes) layout_.frame_bytes = fmt.fmt.pix.sizeimage;
  s = converter_.configure(layout_, config_.frame_w, config_.frame_h, config_.fit);
  if (!s) return error("%s", s.message());
  return Status::ok();
}

void V4l2Source::negotiate_frame_rate() {
  fps_ = 0;
  fps_settable_ = false;
  v4l2_streamparm parm;
  std::memset(&parm, 0, sizeof parm);
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  // Many drivers do not implement G_PARM/S_PARM at all; the rate is then the driver's own.
  if (v4l2_ioctl(device_, fd_, VIDIOC_G_PARM, &parm) != 0) return;
  fps_settable_ = (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) != 0;
  if (fps_settable_ && config_.fps > 0) {
    parm.parm.capture.timeperframe.numerator = 1;
    parm.parm.capture.timeperframe.denominator = static_cast<uint32_t>(config_.fps);
    if (v4l2_ioctl(device_, fd_, VIDIOC_S_PARM, &parm) != 0) v4l2_ioctl(device_, fd_, VIDIOC_G_PARM, &parm);
  }
  const v4l2_fract& t = parm.parm.capture.timeperframe;
  if (t.numerator > 0 && t.denominator > 0) fps_ = static_cast<double>(t.denominator) / t.numerator;
}

Status V4l2Source::map_buffers() {
  v4l2_requestbuffers req;
  std::memset(&req, 0, sizeof req);
  req.count = static_cast<uint32_t>(config_.buffer_count < kMinBuffers ? kMinBuffers : config_.buffer_count);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (v4l2_ioctl(device_, fd_, VIDIOC_REQBUFS, &req) != 0) {
    const int err = errno;
    if (err == EINVAL) return error("the driver does not support mmap streaming buffers");
    return error("VIDIOC_REQBUFS failed: %s%s", std::strerror(err),
                 err == EBUSY ? " (another program is using the camera)" : "");
  }
  buffers_requested_ = true;
  if (req.count < static_cast<uint32_t>(kMinBuffers)) {
    return error("the driver granted %u buffers, at least %d are needed", req.count, kMinBuffers);
  }
  buffers_.assign(req.count, MappedBuffer{});
  for (uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer buf;
    std::memset(&buf, 0, sizeof buf);
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    buf.index = i;
    if (v4l2_ioctl(device_, fd_, VIDIOC_QUERYBUF, &buf) != 0) {
      return error("VIDIOC_QUERYBUF %u failed: %s", i, std::strerror(errno));
    }
    void* data = device_.mmap(buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buf.m.offset);
    if (data == MAP_FAILED) return error("mmap of buffer %u (%u bytes) failed: %s", i, buf.length, std::strerror(errno));
    buffers_[i] = MappedBuffer{data, buf.length};
    if (buf.length < luma_bytes_needed(layout_)) {
      return error("buffer %u holds %u bytes, a %dx%d %s frame needs %zu", i, buf.length, layout_.width,
                   layout_.height, pixel_format_name(layout_.format), luma_bytes_needed(layout_));
    }
  }
  return Status::ok();
}

Status V4l2Source::start_streaming() {
  for (uint32_t i = 0; i < buffers_.size(); ++i) {
    Status s = requeue(i);
    if (!s) return s;
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (v4l2_ioctl(device_, fd_, VIDIOC_STREAMON, &type) != 0) {
    return error("VIDIOC_STREAMON failed: %s", std::strerror(errno));
  }
  streaming_ = true;
  return Status::ok();
}

Status V4l2Source::requeue(uint32_t index) {
  v4l2_buffer buf;
  std::memset(&buf, 0, sizeof buf);
  buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buf.memory = V4L2_MEMORY_MMAP;
  buf.index = index;
  if (v4l2_ioctl(device_, fd_, VIDIOC_QBUF, &buf) != 0) {
    const int err = errno;
    if (err == ENODEV) return error("device removed (VIDIOC_QBUF: %s)", std::strerror(err));
    return error("VIDIOC_QBUF %u failed: %s", index, std::strerror(err));
  }
  return Status::ok();
}

Status V4l2Source::next(CapturedFrame* out, int timeout_ms) {
  return next_into(out, frame_.pixels.data(), frame_.width, timeout_ms);
}

Status V4l2Source::next_into(CapturedFrame* out, uint8_t* dst, int stride_bytes, int timeout_ms) {
  if (!failure_) return failure_;
  if (!streaming_) return error("next() before a successful start()");
  const int64_t deadline_us = timeout_ms < 0 ? 0 : monotonic_us() + static_cast<int64_t>(timeout_ms) * 1000;
  for (;;) {
    int wait_ms = -1;
    if (timeout_ms >= 0) {
      const int64_t left_us = deadline_us - monotonic_us();
      wait_ms = left_us <= 0 ? 0 : static_cast<int>((left_us + 999) / 1000);
    }
    pollfd p{fd_, POLLIN, 0};
    const int ready = device_.poll(&p, 1, wait_ms);
    if (ready < 0) {
      if (errno == EINTR) continue;  // a signal: wait again for the time left
      return failure_ = error("poll failed: %s", std::strerror(errno));
    }
    if (ready == 0) return error("no frame within %d ms (timed out)", timeout_ms);
    if (p.revents & POLLNVAL) return failure_ = error("poll: file descriptor no longer valid");
    // POLLERR (e.g. device gone) falls through: DQBUF reports the reason.

    v4l2_buffer buf;
    std::memset(&buf, 0, sizeof buf);
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    if (device_.ioctl(fd_, VIDIOC_DQBUF, &buf) != 0) {
      const int err = errno;
      if (err == EAGAIN || err == EINTR) continue;  // woken without a filled buffer
      if (err == ENODEV) return failure_ = error("device removed while streaming (VIDIOC_DQBUF: %s)", std::strerror(err));
      return failure_ = error("VIDIOC_DQBUF failed: %s", std::strerror(err));
    }
    if (buf.index >= buffers_.size()) {
      return failure_ = error("driver returned buffer index %u of %zu", buf.index, buffers_.size());
    }
    if (buf.flags & V4L2_BUF_FLAG_ERROR) {  // corrupt frame: skip it, keep the buffer cycling
      ++corrupt_frames_;
      Status s = requeue(buf.index);
      if (!s) return failure_ = s;
      continue;
    }
    const MappedBuffer& mapped = buffers_[buf.index];
    const size_t bytes = buf.bytesused > 0 && buf.bytesused <= mapped.length ? buf.bytesused : mapped.length;
    Status converted = converter_.convert(static_cast<const uint8_t*>(mapped.data), bytes, dst, stride_bytes);
    // The buffer goes back to the driver before the frame is used: the conversion owns a copy.
    Status queued = requeue(buf.index);
    if (!converted) return failure_ = error("buffer %u: %s", buf.index, converted.message());
    if (!queued) failure_ = queued;  // deliver this frame; the next call reports the loss

    const bool monotonic = (buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
    out->image = image::GrayView{dst, config_.frame_w, config_.frame_h, stride_bytes};
    out->t_capture_us = monotonic ? static_cast<int64_t>(buf.timestamp.tv_sec) * 1000000 + buf.timestamp.tv_usec
                                  : monotonic_us();
    out->sequence = buf.sequence;
    out->source = converter_.geometry();
    out->end_of_stream = false;
    return Status::ok();
  }
}

void V4l2Source::stop() {
  if (fd_ >= 0 && streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    v4l2_ioctl(device_, fd_, VIDIOC_STREAMOFF, &type);
  }
  streaming_ = false;
  for (MappedBuffer& b : buffers_) {
    if (b.data) device_.munmap(b.data, b.length);
  }
  buffers_.clear();
  if (fd_ >= 0 && buffers_requested_) {
    // Count 0 frees the driver's buffers, so the next start (or program) can allocate again.
    v4l2_requestbuffers req;
    std::memset(&req, 0, sizeof req);
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    v4l2_ioctl(device_, fd_, VIDIOC_REQBUFS, &req);
  }
  buffers_requested_ = false;
  if (fd_ >= 0) device_.close(fd_);
  fd_ = -1;
  description_ = name_;
}

}  // namespace xfeat::capture
