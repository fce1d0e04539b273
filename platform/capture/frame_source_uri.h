// The --source URI grammar, parsed without touching any device or file:
//
//   images:DIR                      image files of DIR, sorted by name
//   raw:FILE:WxH:FORMAT             raw frames; FILE `-` is stdin; FORMAT GREY|YUYV|UYVY|NV12
//   v4l2:/dev/videoN[:WxH[@FPS]]    V4L2 camera, optionally at a capture size and frame rate;
//                                   any device path works (/dev/v4l/by-id/..., /dev/v4l/by-path/...)
//   libcamera[:INDEX]               libcamera camera INDEX (default 0), if built with libcamera
#pragma once

#include <string>

#include "platform/capture/pixel_format.h"
#include "xfeat/status.h"

namespace xfeat::capture {

enum class SourceKind { kImages, kRaw, kV4l2, kLibcamera };

struct FrameSourceUri {
  SourceKind kind = SourceKind::kImages;
  std::string path;                 // directory, file or device node
  int width = 0, height = 0;        // raw: frame size; v4l2: requested capture size (0 = choose)
  int fps = 0;                      // v4l2: requested rate (0 = driver default)
  PixelFormat format = PixelFormat::kGrey;  // raw only
  int camera_index = 0;             // libcamera only
};

// The error quotes the URI and shows the grammar above.
Status parse_frame_source_uri(const std::string& uri, FrameSourceUri* out);

}  // namespace xfeat::capture
