// Read-only questions to a V4L2 node: what it is (QUERYCAP), which pixel formats it offers
// (ENUM_FMT) and at which sizes (ENUM_FRAMESIZES). Used to negotiate a capture format and to list
// devices. These run when a source starts, so they may allocate.
#pragma once

#include <linux/videodev2.h>

#include <cstdint>
#include <string>
#include <vector>

#include "platform/capture/v4l2_device.h"
#include "xfeat/status.h"

namespace xfeat::capture {

struct V4l2Identity {
  std::string card;
  std::string driver;
  std::string bus_info;
  uint32_t caps = 0;  // the node's own capabilities (device_caps when the driver reports them)
};

// VIDIOC_QUERYCAP. ENOTTY (not a V4L2 node) and other failures give an error naming `path`.
Status query_identity(V4l2Device& device, int fd, const char* path, V4l2Identity* out);

bool can_capture(uint32_t caps);  // single-planar video capture
bool can_stream(uint32_t caps);   // mmap streaming I/O

// Capability bits as words ("video-capture streaming read-write ..."), for messages.
std::string capability_names(uint32_t caps);

struct V4l2FrameSize {
  // A discrete size has min == max; stepwise and continuous ranges give the bounds and step.
  int min_w = 0, min_h = 0, max_w = 0, max_h = 0, step_w = 1, step_h = 1;
  bool discrete() const { return min_w == max_w && min_h == max_h; }
};

struct V4l2Format {
  uint32_t fourcc = 0;
  std::string description;           // driver's text, e.g. "Motion-JPEG"
  std::vector<V4l2FrameSize> sizes;  // empty when the driver does not enumerate sizes
};

// VIDIOC_ENUM_FMT (capture buffers) and, per format, VIDIOC_ENUM_FRAMESIZES.
Status enumerate_formats(V4l2Device& device, int fd, std::vector<V4l2Format>* out);

// "MJPG (Motion-JPEG), YUYV (YUYV 4:2:2)"; "none" for an empty list.
std::string format_names(const std::vector<V4l2Format>& formats);

// "640x480 1280x720" or "160x120-1920x1080 step 2x2"; "sizes not enumerated" for none.
std::string frame_size_names(const std::vector<V4l2FrameSize>& sizes);

}  // namespace xfeat::capture
