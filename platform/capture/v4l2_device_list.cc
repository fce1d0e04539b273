#include "platform/capture/v4l2_device_list.h"

#include <fcntl.h>

#include <cerrno>
#include <cstring>

#include "platform/capture/pixel_format.h"
#include "platform/capture/v4l2_format_choice.h"

namespace xfeat::capture {
namespace {

V4l2DeviceInfo query_node(V4l2Device& device, const std::string& path) {
  V4l2DeviceInfo info;
  info.path = path;
  // Listing must not disturb a camera another program streams from: open, ask, close.
  const int fd = device.open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    info.problem = std::string("cannot open: ") + std::strerror(errno);
    return info;
  }
  Status s = query_identity(device, fd, path.c_str(), &info.identity);
  if (!s) {
    info.problem = s.message();
  } else {
    info.capture = can_capture(info.identity.caps) && can_stream(info.identity.caps);
    if (info.capture) {
      s = enumerate_formats(device, fd, &info.formats);
      if (!s) info.problem = s.message();
    }
  }
  device.close(fd);
  return info;
}

}  // namespace

Status list_v4l2_devices(V4l2Device& device, std::vector<V4l2DeviceInfo>* out) {
  out->clear();
  std::vector<std::string> paths;
  Status s = device.list_video_nodes(&paths);
  if (!s) return s;
  for (const std::string& path : paths) out->push_back(query_node(device, path));
  return Status::ok();
}

std::string format_v4l2_device_list(const std::vector<V4l2DeviceInfo>& devices) {
  std::string text;
  int capture_count = 0;
  for (const V4l2DeviceInfo& d : devices) {
    if (!d.capture) continue;
    ++capture_count;
    text += d.path + ": " + d.identity.card + "\n";
    text += "  driver: " + d.identity.driver + ", bus: " + d.identity.bus_info + "\n";
    text += "  capabilities: " + capability_names(d.identity.caps) + "\n";
    PixelFormat chosen;
    const int pick = choose_capture_format(d.formats, &chosen);
    if (d.formats.empty()) text += "  formats: none reported\n";
    for (size_t i = 0; i < d.formats.size(); ++i) {
      const V4l2Format& f = d.formats[i];
      text += std::string("  ") + fourcc_text(f.fourcc).text;
      if (!f.description.empty()) text += " (" + f.description + ")";
      text += ": " + frame_size_names(f.sizes);
      if (static_cast<int>(i) == pick) text += "   <- used by v4l2:" + d.path;
      text += "\n";
    }
    if (pick < 0 && !d.formats.empty()) {
      text += "  (no GREY, YUYV, UYVY or NV12 format: xfeat cannot use this device)\n";
    }
    if (!d.problem.empty()) text += "  problem: " + d.problem + "\n";
  }
  if (capture_count == 0) text += "no V4L2 capture devices found\n";
  std::string others;
  for (const V4l2DeviceInfo& d : devices) {
    if (d.capture) continue;
    others += "  " + d.path + ": ";
    if (!d.problem.empty()) {
      others += d.problem;
    } else {
      others += d.identity.card + " (" + d.identity.driver + "; " + capability_names(d.identity.caps) + ")";
    }
    others += "\n";
  }
  if (!others.empty()) text += "other video nodes (not usable for capture):\n" + others;
  return text;
}

bool find_default_camera(V4l2Device& device, std::string* path) {
  std::vector<std::string> paths;
  if (!device.list_video_nodes(&paths)) return false;
  // Prefer a camera xfeat can read; else the first capture node, whose start() explains why not.
  std::string first_capture;
  for (const std::string& p : paths) {
    V4l2DeviceInfo info = query_node(device, p);
    if (!info.capture || !info.problem.empty()) continue;
    PixelFormat chosen;
    if (choose_capture_format(info.formats, &chosen) >= 0) {
      *path = p;
      return true;
    }
    if (first_capture.empty()) first_capture = p;
  }
  if (first_capture.empty()) return false;
  *path = first_capture;
  return true;
}

}  // namespace xfeat::capture
