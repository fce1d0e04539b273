#include "platform/capture/frame_converter.h"

#include "platform/capture/luma_extract.h"

namespace xfeat::capture {

Status FrameConverter::configure(const FrameLayout& input, int dst_w, int dst_h, FitMode fit) {
  resizer_.reset();
  if (input.width <= 0 || input.height <= 0 || dst_w <= 0 || dst_h <= 0) {
    return Status::error("cannot convert %dx%d frames to %dx%d", input.width, input.height, dst_w, dst_h);
  }
  input_ = input;
  dst_w_ = dst_w;
  dst_h_ = dst_h;
  region_ = fit_region(input.width, input.height, dst_w, dst_h, fit);
  geometry_ = fit_geometry(input.width, input.height, region_, dst_w, dst_h);
  resizer_.emplace(region_.width, region_.height, dst_w, dst_h);
  if (!resizer_->status()) {
    Status s = resizer_->status();
    resizer_.reset();
    return s;
  }
  // Packed formats go through a luma copy of the region unless it can land in dst directly.
  const bool direct = region_.width == dst_w && region_.height == dst_h;
  if (!luma_is_plane(input.format) && !direct) {
    luma_.assign(static_cast<size_t>(region_.width) * region_.height, 0);
  } else {
    luma_.clear();
    luma_.shrink_to_fit();
  }
  return Status::ok();
}

Status FrameConverter::convert(const uint8_t* frame, size_t bytes, uint8_t* dst, int dst_stride) {
  if (!resizer_) return Status::error("frame converter used before configure()");
  const size_t needed = luma_bytes_needed(input_);
  if (bytes < needed) {
    return Status::error("%s %dx%d frame has %zu bytes, needs at least %zu", pixel_format_name(input_.format),
                         input_.width, input_.height, bytes, needed);
  }
  if (luma_is_plane(input_.format)) {
    image::GrayView plane = luma_plane_view(input_, frame);
    image::GrayView region{plane.row(region_.y) + region_.x, region_.width, region_.height, plane.stride_bytes};
    return resizer_->resize(region, dst, dst_stride);
  }
  if (luma_.empty()) {  // region is already the graph size
    extract_luma(input_, frame, region_.x, region_.y, region_.width, region_.height, dst, dst_stride);
    return Status::ok();
  }
  extract_luma(input_, frame, region_.x, region_.y, region_.width, region_.height, luma_.data(), region_.width);
  return resizer_->resize(image::GrayView{luma_.data(), region_.width, region_.height, region_.width}, dst,
                          dst_stride);
}

}  // namespace xfeat::capture
