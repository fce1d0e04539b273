// One captured frame (any PixelFormat, any size) -> one grey frame of the graph's size: luma
// extraction, the FitMode region, then OpenCV-exact area resizing. configure() allocates the
// tables and scratch for one input layout; convert() then runs without touching the heap, so
// sources configure once when they start.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "xfeat/frame_fit.h"
#include "platform/capture/pixel_format.h"
#include "runtime/image/resize_area.h"
#include "xfeat/status.h"

namespace xfeat::capture {

class FrameConverter {
 public:
  Status configure(const FrameLayout& input, int dst_w, int dst_h, FitMode fit);

  // `frame` holds `bytes` bytes laid out as configured; dst gets dst_h rows of dst_w bytes.
  // Errors when the buffer is too small for the configured layout.
  Status convert(const uint8_t* frame, size_t bytes, uint8_t* dst, int dst_stride);

  bool configured() const { return resizer_.has_value(); }
  const FrameLayout& input() const { return input_; }
  const CropRect& region() const { return region_; }
  // Graph-frame pixels -> input pixels, for CapturedFrame::source.
  const SourceGeometry& geometry() const { return geometry_; }

 private:
  FrameLayout input_;
  CropRect region_;
  SourceGeometry geometry_;
  int dst_w_ = 0, dst_h_ = 0;
  std::optional<image::AreaResizer> resizer_;  // region size -> dst size
  std::vector<uint8_t> luma_;                  // packed formats: the region's luma before resizing
};

}  // namespace xfeat::capture
