#include "tests/capture/fake_v4l2_device.h"

#include <sys/mman.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "platform/capture/pixel_format.h"
#include "tests/capture/test_frames.h"

namespace xfeat::capture::testing {
namespace {

constexpr size_t kLogCapacity = 1 << 14;
constexpr int64_t kFrameIntervalUs = 33333;

void copy_text(uint8_t* dst, size_t size, const std::string& text) {
  std::memset(dst, 0, size);
  std::memcpy(dst, text.data(), text.size() < size - 1 ? text.size() : size - 1);
}

// Bytes per pixel of the first plane, and the frame size, for the formats the fake can fill.
// Unknown fourccs (MJPG...) get 2 bytes per pixel: never streamed by the tests.
void frame_geometry(uint32_t fourcc, uint32_t w, uint32_t h, int padding, uint32_t* stride, uint32_t* size) {
  PixelFormat f;
  const bool known = fourcc_to_pixel_format(fourcc, &f);
  const uint32_t bpp = (!known || f == PixelFormat::kYuyv || f == PixelFormat::kUyvy) ? 2 : 1;
  *stride = w * bpp + static_cast<uint32_t>(padding);
  *size = *stride * h;
  if (known && f == PixelFormat::kNv12) *size = *stride * h + *stride * (h / 2);
}

}  // namespace

FakeV4l2Device::FakeV4l2Device() { fd_node_.reserve(64); }

FakeV4l2Node& FakeV4l2Device::add_node(const std::string& path) {
  nodes_.push_back(std::make_unique<FakeV4l2Node>());
  FakeV4l2Node& n = *nodes_.back();
  n.path = path;
  n.dequeued.reserve(kLogCapacity);
  n.queued.reserve(kLogCapacity);
  return n;
}

int FakeV4l2Device::open(const char* path, int /*flags*/) {
  for (size_t i = 0; i < nodes_.size(); ++i) {
    FakeV4l2Node& n = *nodes_[i];
    if (n.path != path) continue;
    if (n.open_errno) {
      errno = n.open_errno;
      return -1;
    }
    ++n.open_count;
    fd_node_.push_back(static_cast<int>(i));
    return kFirstFd + static_cast<int>(fd_node_.size()) - 1;
  }
  errno = ENOENT;
  return -1;
}

FakeV4l2Node* FakeV4l2Device::node_for(int fd) {
  const int slot = fd - kFirstFd;
  if (slot < 0 || slot >= static_cast<int>(fd_node_.size()) || fd_node_[slot] < 0) return nullptr;
  return nodes_[static_cast<size_t>(fd_node_[slot])].get();
}

int FakeV4l2Device::close(int fd) {
  FakeV4l2Node* n = node_for(fd);
  if (!n) {
    errno = EBADF;
    return -1;
  }
  ++n->close_count;
  fd_node_[static_cast<size_t>(fd - kFirstFd)] = -1;
  return 0;
}

int FakeV4l2Device::open_fds() const {
  int open = 0;
  for (int node : fd_node_) open += node >= 0;
  return open;
}

FakeEvent FakeV4l2Device::peek(FakeV4l2Node& n) const {
  if (n.unplugged) return FakeEvent::kUnplug;
  return n.script_pos < n.script.size() ? n.script[n.script_pos] : FakeEvent::kFrame;
}

int FakeV4l2Device::poll(pollfd* fds, nfds_t count, int /*timeout_ms*/) {
  if (count != 1) std::abort();  // the source polls its one device
  FakeV4l2Node* n = node_for(fds[0].fd);
  if (!n) {
    fds[0].revents = POLLNVAL;
    return 1;
  }
  switch (peek(*n)) {
    case FakeEvent::kPollEintr:
      ++n->script_pos;
      errno = EINTR;
      return -1;
    case FakeEvent::kPollTimeout:
      ++n->script_pos;
      return 0;
    case FakeEvent::kUnplug:
      n->unplugged = true;
      n->script_pos += n->script_pos < n->script.size();
      fds[0].revents = POLLERR | POLLIN;
      return 1;
    default:
      // A real driver would block with nothing queued; the fake reports it as a timeout.
      if (!n->streaming || n->ring_count == 0) return 0;
      fds[0].revents = POLLIN;
      return 1;
  }
}

void FakeV4l2Device::fill_buffer(FakeV4l2Node& n, uint32_t index) {
  PixelFormat f;
  if (fourcc_to_pixel_format(n.fourcc, &f)) {
    write_frame(f, static_cast<int>(n.width), static_cast<int>(n.height), static_cast<int>(n.bytesperline),
                n.frames_delivered, n.memory[index].data());
  }
}

int FakeV4l2Device::ioctl(int fd, unsigned long request, void* arg) {
  FakeV4l2Node* n = node_for(fd);
  if (!n) {
    errno = EBADF;
    return -1;
  }
  if (n->unplugged && request != VIDIOC_STREAMOFF && request != VIDIOC_REQBUFS) {
    errno = ENODEV;
    return -1;
  }
  return handle(*n, request, arg);
}

int FakeV4l2Device::handle(FakeV4l2Node& n, unsigned long request, void* arg) {
  switch (request) {
    case VIDIOC_QUERYCAP: {
      auto* cap = static_cast<v4l2_capability*>(arg);
      std::memset(cap, 0, sizeof *cap);
      copy_text(cap->card, sizeof cap->card, n.card);
      copy_text(cap->driver, sizeof cap->driver, n.driver);
      copy_text(cap->bus_info, sizeof cap->bus_info, n.bus_info);
      cap->device_caps = n.caps;
      cap->capabilities = n.caps | V4L2_CAP_DEVICE_CAPS;
      return 0;
    }
    case VIDIOC_ENUM_FMT: {
      auto* desc = static_cast<v4l2_fmtdesc*>(arg);
      if (desc->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || desc->index >= n.formats.size()) break;
      const FakeFormat& f = n.formats[desc->index];
      desc->pixelformat = f.fourcc;
      copy_text(desc->description, sizeof desc->description, f.description);
      return 0;
    }
    case VIDIOC_ENUM_FRAMESIZES: {
      auto* size = static_cast<v4l2_frmsizeenum*>(arg);
      for (const FakeFormat& f : n.formats) {
        if (f.fourcc != size->pixel_format || size->index >= f.sizes.size()) continue;
        size->type = V4L2_FRMSIZE_TYPE_DISCRETE;
        size->discrete.width = static_cast<uint32_t>(f.sizes[size->index].first);
        size->discrete.height = static_cast<uint32_t>(f.sizes[size->index].second);
        return 0;
      }
      break;
    }
    case VIDIOC_S_FMT: {
      auto* fmt = static_cast<v4l2_format*>(arg);
      if (fmt->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || n.formats.empty()) break;
      if (n.buffers_allocated) {
        errno = EBUSY;
        return -1;
      }
      // Like a driver: an unknown format becomes the first one, the size the nearest offered.
      const FakeFormat* chosen = &n.formats[0];
      for (const FakeFormat& f : n.formats) {
        if (f.fourcc == fmt->fmt.pix.pixelformat) chosen = &f;
      }
      const long want_w = fmt->fmt.pix.width, want_h = fmt->fmt.pix.height;
      uint32_t w = fmt->fmt.pix.width, h = fmt->fmt.pix.height;
      long best = -1;
      for (const auto& s : chosen->sizes) {
        const long d = std::labs(s.first - want_w) + std::labs(s.second - want_h);
        if (best < 0 || d < best) {
          best = d;
          w = static_cast<uint32_t>(s.first);
          h = static_cast<uint32_t>(s.second);
        }
      }
      n.fourcc = chosen->fourcc;
      n.width = w;
      n.height = h;
      frame_geometry(n.fourcc, w, h, n.row_padding, &n.bytesperline, &n.sizeimage);
      fmt->fmt.pix.pixelformat = n.fourcc;
      fmt->fmt.pix.width = w;
      fmt->fmt.pix.height = h;
      fmt->fmt.pix.bytesperline = n.bytesperline;
      fmt->fmt.pix.sizeimage = n.sizeimage;
      fmt->fmt.pix.field = V4L2_FIELD_NONE;
      return 0;
    }
    case VIDIOC_G_PARM:
    case VIDIOC_S_PARM: {
      auto* parm = static_cast<v4l2_streamparm*>(arg);
      if (!n.frame_rate_settable) break;
      if (request == VIDIOC_S_PARM && parm->parm.capture.timeperframe.numerator == 1) {
        n.fps_denominator = parm->parm.capture.timeperframe.denominator;
      }
      parm->parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
      parm->parm.capture.timeperframe.numerator = 1;
      parm->parm.capture.timeperframe.denominator = n.fps_denominator;
      return 0;
    }
    case VIDIOC_REQBUFS: {
      auto* req = static_cast<v4l2_requestbuffers*>(arg);
      if (req->memory != V4L2_MEMORY_MMAP) break;
      if (n.streaming || n.mapped > 0) {
        errno = EBUSY;
        return -1;
      }
      const uint32_t count = req->count < n.max_buffers ? req->count : n.max_buffers;
      n.memory.assign(count, std::vector<uint8_t>(n.sizeimage, 0));
      n.in_queue.assign(count, false);
      n.ring.assign(count, 0);
      n.ring_head = n.ring_count = 0;
      n.buffers_allocated = count;
      req->count = count;
      return 0;
    }
    case VIDIOC_QUERYBUF: {
      auto* buf = static_cast<v4l2_buffer*>(arg);
      if (buf->index >= n.buffers_allocated) break;
      buf->length = n.sizeimage;
      buf->m.offset = static_cast<uint32_t>(buf->index * kOffsetStep);
      return 0;
    }
    case VIDIOC_QBUF: {
      auto* buf = static_cast<v4l2_buffer*>(arg);
      if (buf->index >= n.buffers_allocated || n.in_queue[buf->index]) break;  // a double QBUF is a bug
      n.in_queue[buf->index] = true;
      n.ring[(n.ring_head + n.ring_count) % n.ring.size()] = buf->index;
      ++n.ring_count;
      if (n.queued.size() < n.queued.capacity()) n.queued.push_back(buf->index);
      return 0;
    }
    case VIDIOC_DQBUF: {
      auto* buf = static_cast<v4l2_buffer*>(arg);
      const FakeEvent event = peek(n);
      if (event == FakeEvent::kDqbufEagain || event == FakeEvent::kDqbufEintr) {
        ++n.script_pos;
        errno = event == FakeEvent::kDqbufEagain ? EAGAIN : EINTR;
        return -1;
      }
      if (!n.streaming || n.ring_count == 0) {
        errno = EAGAIN;  // non-blocking and nothing filled
        return -1;
      }
      if (event == FakeEvent::kFrame || event == FakeEvent::kCorruptFrame) {
        n.script_pos += n.script_pos < n.script.size();
      }
      const uint32_t index = n.ring[n.ring_head];
      n.ring_head = (n.ring_head + 1) % n.ring.size();
      --n.ring_count;
      n.in_queue[index] = false;
      fill_buffer(n, index);
      std::memset(buf, 0, sizeof *buf);
      buf->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      buf->memory = V4L2_MEMORY_MMAP;
      buf->index = index;
      buf->bytesused = n.sizeimage;
      buf->length = n.sizeimage;
      buf->sequence = static_cast<uint32_t>(n.frames_delivered);
      buf->flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | (event == FakeEvent::kCorruptFrame ? V4L2_BUF_FLAG_ERROR : 0);
      const int64_t t = 1000000 + static_cast<int64_t>(n.frames_delivered) * kFrameIntervalUs;
      buf->timestamp.tv_sec = t / 1000000;
      buf->timestamp.tv_usec = t % 1000000;
      ++n.frames_delivered;
      if (n.dequeued.size() < n.dequeued.capacity()) n.dequeued.push_back(index);
      return 0;
    }
    case VIDIOC_STREAMON:
      if (n.fail_streamon_errno) {
        errno = n.fail_streamon_errno;
        return -1;
      }
      n.streaming = true;
      return 0;
    case VIDIOC_STREAMOFF:
      n.streaming = false;
      // As in V4L2: STREAMOFF returns every queued buffer to the application.
      for (size_t i = 0; i < n.in_queue.size(); ++i) n.in_queue[i] = false;
      n.ring_head = n.ring_count = 0;
      return 0;
    default:
      errno = ENOTTY;
      return -1;
  }
  errno = EINVAL;
  return -1;
}

void* FakeV4l2Device::mmap(size_t length, int /*prot*/, int /*flags*/, int fd, off_t offset) {
  FakeV4l2Node* n = node_for(fd);
  const off_t index = offset / kOffsetStep;
  if (!n || offset % kOffsetStep != 0 || index >= static_cast<off_t>(n->buffers_allocated) ||
      length > n->memory[static_cast<size_t>(index)].size()) {
    errno = EINVAL;
    return MAP_FAILED;
  }
  ++n->mapped;
  return n->memory[static_cast<size_t>(index)].data();
}

int FakeV4l2Device::munmap(void* address, size_t /*length*/) {
  for (auto& n : nodes_) {
    for (auto& m : n->memory) {
      if (m.data() == address) {
        --n->mapped;
        return 0;
      }
    }
  }
  errno = EINVAL;
  return -1;
}

Status FakeV4l2Device::list_video_nodes(std::vector<std::string>* paths) {
  paths->clear();
  for (auto& n : nodes_) paths->push_back(n->path);
  return Status::ok();
}

}  // namespace xfeat::capture::testing
