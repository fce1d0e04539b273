// `xfeat devices`: what V4L2 cameras this board has, and which one is the default when no
// --source is given. Reaches the kernel through the V4l2Device seam.
#pragma once

#include <string>
#include <vector>

#include "platform/capture/v4l2_device.h"
#include "platform/capture/v4l2_query.h"
#include "xfeat/status.h"

namespace xfeat::capture {

struct V4l2DeviceInfo {
  std::string path;  // /dev/videoN
  V4l2Identity identity;
  bool capture = false;             // single-planar video capture with streaming: usable as v4l2:PATH
  std::vector<V4l2Format> formats;  // with their frame sizes; empty for non-capture nodes
  std::string problem;              // why the node could not be queried (open failed...), else empty
};

// Every /dev/video* node, capture-capable or not, in index order.
Status list_v4l2_devices(V4l2Device& device, std::vector<V4l2DeviceInfo>* out);

// Human-readable listing: each capture device with card, driver, bus, capabilities, formats and
// sizes (marking the format xfeat would choose); other nodes (codecs, ISP, metadata) on one line
// each. No capture device: "no V4L2 capture devices found".
std::string format_v4l2_device_list(const std::vector<V4l2DeviceInfo>& devices);

// The default camera when no --source is given: the first capture-capable /dev/videoN offering a
// format xfeat converts, else the first capture-capable one. False when there is none.
bool find_default_camera(V4l2Device& device, std::string* path);

}  // namespace xfeat::capture
