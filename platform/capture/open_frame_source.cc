#include "xfeat/open_frame_source.h"

#include "platform/capture/frame_source_uri.h"
#include "platform/capture/image_directory_source.h"
#include "platform/capture/libcamera_source.h"
#include "platform/capture/raw_stream_source.h"
#include "platform/capture/v4l2_source.h"

namespace xfeat::capture {

Status open_frame_source(const std::string& uri, int frame_w, int frame_h, std::unique_ptr<FrameSource>* out,
                         const SourceOptions& options) {
  if (frame_w <= 0 || frame_h <= 0) {
    return Status::error("%s: frame size %dx%d is not positive", uri.c_str(), frame_w, frame_h);
  }
  FrameSourceUri parsed;
  Status s = parse_frame_source_uri(uri, &parsed);
  if (!s) return s;
  switch (parsed.kind) {
    case SourceKind::kImages:
      *out = std::make_unique<ImageDirectorySource>(parsed.path, frame_w, frame_h, options.fit);
      return Status::ok();
    case SourceKind::kRaw:
      *out = std::make_unique<RawStreamSource>(parsed.path, parsed.width, parsed.height, parsed.format, frame_w,
                                               frame_h, options.fit);
      return Status::ok();
    case SourceKind::kV4l2: {
      V4l2SourceConfig config;
      config.path = parsed.path;
      config.capture_w = parsed.width;
      config.capture_h = parsed.height;
      config.fps = parsed.fps;
      config.frame_w = frame_w;
      config.frame_h = frame_h;
      config.fit = options.fit;
      config.buffer_count = options.buffer_count;
      *out = std::make_unique<V4l2Source>(options.v4l2 ? *options.v4l2 : linux_v4l2_device(), config);
      return Status::ok();
    }
    case SourceKind::kLibcamera:
      return open_libcamera_source(parsed.camera_index, frame_w, frame_h, options.fit, options.buffer_count, out);
  }
  return Status::error("%s: unhandled source kind", uri.c_str());
}

}  // namespace xfeat::capture
