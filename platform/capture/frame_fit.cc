#include "xfeat/frame_fit.h"

#include <cstdint>
#include <cstring>

namespace xfeat::capture {

const char* fit_mode_name(FitMode mode) { return mode == FitMode::kResize ? "resize" : "crop"; }

Status parse_fit_mode(const char* name, FitMode* out) {
  if (std::strcmp(name, "resize") == 0) {
    *out = FitMode::kResize;
  } else if (std::strcmp(name, "crop") == 0) {
    *out = FitMode::kCentreCrop;
  } else {
    return Status::error("unknown fit mode '%s' (expected resize or crop)", name);
  }
  return Status::ok();
}

CropRect fit_region(int src_w, int src_h, int dst_w, int dst_h, FitMode mode) {
  CropRect r{0, 0, src_w, src_h};
  if (mode == FitMode::kResize) return r;
  // Compare aspect ratios exactly in integers: src_w / src_h vs dst_w / dst_h.
  const int64_t src_ratio = static_cast<int64_t>(src_w) * dst_h;
  const int64_t dst_ratio = static_cast<int64_t>(dst_w) * src_h;
  if (src_ratio > dst_ratio) {  // source is wider: keep full height, rounded width
    r.width = static_cast<int>((static_cast<int64_t>(src_h) * dst_w * 2 + dst_h) / (2 * dst_h));
  } else if (src_ratio < dst_ratio) {  // source is taller: keep full width
    r.height = static_cast<int>((static_cast<int64_t>(src_w) * dst_h * 2 + dst_w) / (2 * dst_w));
  }
  if (r.width < 1) r.width = 1;
  if (r.height < 1) r.height = 1;
  r.x = (src_w - r.width) / 2;
  r.y = (src_h - r.height) / 2;
  return r;
}

SourceGeometry fit_geometry(int src_w, int src_h, const CropRect& region, int dst_w, int dst_h) {
  SourceGeometry g;
  g.source_width = src_w;
  g.source_height = src_h;
  g.x0 = static_cast<float>(region.x);
  g.y0 = static_cast<float>(region.y);
  g.to_source_x = static_cast<float>(region.width) / static_cast<float>(dst_w);
  g.to_source_y = static_cast<float>(region.height) / static_cast<float>(dst_h);
  return g;
}

}  // namespace xfeat::capture
