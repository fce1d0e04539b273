#include "platform/capture/frame_source_uri.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace xfeat::capture {
namespace {

constexpr char kGrammar[] =
    "expected images:DIR, raw:FILE:WxH:FORMAT, v4l2:/dev/videoN[:WxH[@FPS]] or libcamera[:INDEX]";

// All of `text` is a positive decimal integer.
bool parse_positive(const std::string& text, int* out) {
  if (text.empty() || text.size() > 6) return false;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
  }
  *out = std::atoi(text.c_str());
  return *out > 0;
}

// "640x480" -> 640, 480.
bool parse_size(const std::string& text, int* w, int* h) {
  const size_t x = text.find('x');
  return x != std::string::npos && parse_positive(text.substr(0, x), w) && parse_positive(text.substr(x + 1), h);
}

bool starts_with(const std::string& s, const char* prefix) { return s.compare(0, std::strlen(prefix), prefix) == 0; }

Status bad(const std::string& uri, const char* why) {
  return Status::error("bad frame source '%s': %s (%s)", uri.c_str(), why, kGrammar);
}

}  // namespace

Status parse_frame_source_uri(const std::string& uri, FrameSourceUri* out) {
  FrameSourceUri r;
  if (starts_with(uri, "images:")) {
    r.kind = SourceKind::kImages;
    r.path = uri.substr(7);
    if (r.path.empty()) return bad(uri, "no directory");
  } else if (starts_with(uri, "raw:")) {
    // Split from the right: the file name may itself contain ':'.
    r.kind = SourceKind::kRaw;
    const std::string rest = uri.substr(4);
    const size_t format_colon = rest.rfind(':');
    const size_t size_colon = format_colon == std::string::npos || format_colon == 0
                                  ? std::string::npos
                                  : rest.rfind(':', format_colon - 1);
    if (size_colon == std::string::npos) return bad(uri, "raw needs FILE:WxH:FORMAT");
    r.path = rest.substr(0, size_colon);
    if (r.path.empty()) return bad(uri, "no file (use - for stdin)");
    if (!parse_size(rest.substr(size_colon + 1, format_colon - size_colon - 1), &r.width, &r.height)) {
      return bad(uri, "frame size must be WxH, e.g. 640x480");
    }
    Status s = parse_pixel_format(rest.substr(format_colon + 1).c_str(), &r.format);
    if (!s) return bad(uri, s.message());
  } else if (starts_with(uri, "v4l2:")) {
    r.kind = SourceKind::kV4l2;
    r.path = uri.substr(5);
    // An optional trailing ":WxH" or ":WxH@FPS". Anything else after the last ':' belongs to the
    // path: /dev/v4l/by-path names contain ':' ("...-usb-0:1.2:1.0-video-index0").
    const size_t colon = r.path.rfind(':');
    if (colon != std::string::npos) {
      std::string mode = r.path.substr(colon + 1);
      int fps = 0, w = 0, h = 0;
      const size_t at = mode.find('@');
      const bool fps_ok = at == std::string::npos || parse_positive(mode.substr(at + 1), &fps);
      if (at != std::string::npos) mode.resize(at);
      if (fps_ok && parse_size(mode, &w, &h)) {
        r.path.resize(colon);
        r.width = w;
        r.height = h;
        r.fps = fps;
      }
    }
    if (r.path.empty()) return bad(uri, "no device (e.g. v4l2:/dev/video0)");
  } else if (uri == "libcamera" || starts_with(uri, "libcamera:")) {
    r.kind = SourceKind::kLibcamera;
    if (uri.size() > 10) {
      const std::string index = uri.substr(10);
      if (index == "0") {
        r.camera_index = 0;
      } else if (!parse_positive(index, &r.camera_index)) {
        return bad(uri, "camera index must be a number");
      }
    }
  } else {
    return bad(uri, "unknown kind");
  }
  *out = r;
  return Status::ok();
}

}  // namespace xfeat::capture
