#include "platform/capture/v4l2_query.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "platform/capture/pixel_format.h"

namespace xfeat::capture {
namespace {

// V4L2 strings are fixed-size arrays, NUL-terminated unless full.
std::string fixed_string(const uint8_t* text, size_t size) {
  const char* s = reinterpret_cast<const char*>(text);
  return std::string(s, strnlen(s, size));
}

}  // namespace

Status query_identity(V4l2Device& device, int fd, const char* path, V4l2Identity* out) {
  v4l2_capability cap;
  std::memset(&cap, 0, sizeof cap);
  if (v4l2_ioctl(device, fd, VIDIOC_QUERYCAP, &cap) != 0) {
    const int err = errno;
    if (err == ENOTTY || err == EINVAL) return Status::error("%s is not a V4L2 device (VIDIOC_QUERYCAP: %s)", path, std::strerror(err));
    return Status::error("%s: VIDIOC_QUERYCAP failed: %s", path, std::strerror(err));
  }
  out->card = fixed_string(cap.card, sizeof cap.card);
  out->driver = fixed_string(cap.driver, sizeof cap.driver);
  out->bus_info = fixed_string(cap.bus_info, sizeof cap.bus_info);
  // `capabilities` covers the whole physical device; device_caps is this node's share.
  out->caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  return Status::ok();
}

bool can_capture(uint32_t caps) { return (caps & V4L2_CAP_VIDEO_CAPTURE) != 0; }
bool can_stream(uint32_t caps) { return (caps & V4L2_CAP_STREAMING) != 0; }

std::string capability_names(uint32_t caps) {
  struct Name {
    uint32_t bit;
    const char* name;
  };
  static constexpr Name kNames[] = {
      {V4L2_CAP_VIDEO_CAPTURE, "video-capture"},
      {V4L2_CAP_VIDEO_CAPTURE_MPLANE, "video-capture-mplane"},
      {V4L2_CAP_VIDEO_OUTPUT, "video-output"},
      {V4L2_CAP_VIDEO_OUTPUT_MPLANE, "video-output-mplane"},
      {V4L2_CAP_VIDEO_M2M, "m2m"},
      {V4L2_CAP_VIDEO_M2M_MPLANE, "m2m-mplane"},
      {V4L2_CAP_META_CAPTURE, "metadata-capture"},
      {V4L2_CAP_STREAMING, "streaming"},
      {V4L2_CAP_READWRITE, "read-write"},
  };
  std::string text;
  for (const Name& n : kNames) {
    if (!(caps & n.bit)) continue;
    if (!text.empty()) text += ' ';
    text += n.name;
  }
  return text.empty() ? "none" : text;
}

Status enumerate_formats(V4l2Device& device, int fd, std::vector<V4l2Format>* out) {
  out->clear();
  for (uint32_t index = 0;; ++index) {
    v4l2_fmtdesc desc;
    std::memset(&desc, 0, sizeof desc);
    desc.index = index;
    desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (v4l2_ioctl(device, fd, VIDIOC_ENUM_FMT, &desc) != 0) {
      if (errno == EINVAL) break;  // past the last format
      return Status::error("VIDIOC_ENUM_FMT failed: %s", std::strerror(errno));
    }
    V4l2Format format;
    format.fourcc = desc.pixelformat;
    format.description = fixed_string(desc.description, sizeof desc.description);
    for (uint32_t size_index = 0;; ++size_index) {
      v4l2_frmsizeenum size;
      std::memset(&size, 0, sizeof size);
      size.index = size_index;
      size.pixel_format = desc.pixelformat;
      if (v4l2_ioctl(device, fd, VIDIOC_ENUM_FRAMESIZES, &size) != 0) break;  // end, or not supported
      V4l2FrameSize fs;
      if (size.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
        fs.min_w = fs.max_w = static_cast<int>(size.discrete.width);
        fs.min_h = fs.max_h = static_cast<int>(size.discrete.height);
        format.sizes.push_back(fs);
      } else {  // stepwise or continuous: one range, reported once
        fs.min_w = static_cast<int>(size.stepwise.min_width);
        fs.max_w = static_cast<int>(size.stepwise.max_width);
        fs.min_h = static_cast<int>(size.stepwise.min_height);
        fs.max_h = static_cast<int>(size.stepwise.max_height);
        fs.step_w = static_cast<int>(size.stepwise.step_width);
        fs.step_h = static_cast<int>(size.stepwise.step_height);
        format.sizes.push_back(fs);
        break;
      }
    }
    out->push_back(std::move(format));
  }
  return Status::ok();
}

std::string format_names(const std::vector<V4l2Format>& formats) {
  if (formats.empty()) return "none";
  std::string text;
  for (const V4l2Format& f : formats) {
    if (!text.empty()) text += ", ";
    text += fourcc_text(f.fourcc).text;
    if (!f.description.empty()) text += " (" + f.description + ")";
  }
  return text;
}

std::string frame_size_names(const std::vector<V4l2FrameSize>& sizes) {
  if (sizes.empty()) return "sizes not enumerated";
  std::string text;
  char buf[64];
  for (const V4l2FrameSize& s : sizes) {
    if (s.discrete()) {
      std::snprintf(buf, sizeof buf, "%dx%d", s.min_w, s.min_h);
    } else {
      std::snprintf(buf, sizeof buf, "%dx%d-%dx%d step %dx%d", s.min_w, s.min_h, s.max_w, s.max_h, s.step_w,
                    s.step_h);
    }
    if (!text.empty()) text += ' ';
    text += buf;
  }
  return text;
}

}  // namespace xfeat::capture
