// The one entry point the CLI needs: a --source URI (frame_source_uri.h) -> an unstarted
// FrameSource producing frames of the graph's size.
#pragma once

#include <memory>
#include <string>

#include "xfeat/frame_fit.h"
#include "xfeat/frame_source.h"
#include "xfeat/image_limits.h"
#include "xfeat/status.h"

namespace xfeat::capture {

class V4l2Device;  // platform/capture/v4l2_device.h: the kernel interface, which tests replace

// No frame for this long means the source has stalled (an error); --source-timeout changes it.
constexpr int kDefaultSourceTimeoutMs = 5000;

struct SourceOptions {
  FitMode fit = FitMode::kResize;  // how frames of another size or aspect become frame_w x frame_h
  int buffer_count = 4;            // camera buffers (v4l2, libcamera); at least 3 are used
  V4l2Device* v4l2 = nullptr;      // the kernel seam; nullptr = the real kernel (tests pass a fake)
  io::ImageLimits image_limits;    // images: each file's size limit (--max-image-pixels)
};

// Parses `uri` and builds the matching source. Only the URI is checked here: devices and files
// are opened by start(), whose error names them.
Status open_frame_source(const std::string& uri, int frame_w, int frame_h, std::unique_ptr<FrameSource>* out,
                         const SourceOptions& options = SourceOptions{});

}  // namespace xfeat::capture
