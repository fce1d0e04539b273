#include "platform/capture/luma_extract.h"

#include <cassert>
#include <cstring>

namespace xfeat::capture {

bool luma_is_plane(PixelFormat format) {
  return format == PixelFormat::kGrey || format == PixelFormat::kNv12;
}

image::GrayView luma_plane_view(const FrameLayout& layout, const uint8_t* frame) {
  assert(luma_is_plane(layout.format));
  return image::GrayView{frame, layout.width, layout.height, layout.stride_bytes};
}

namespace {

// Every second byte from `first`: the luma of one packed 4:2:2 row.
void every_second_byte(const uint8_t* first, int n, uint8_t* dst) {
  for (int x = 0; x < n; ++x) dst[x] = first[2 * x];
}

}  // namespace

void extract_luma(const FrameLayout& layout, const uint8_t* frame, int x0, int y0, int w, int h,
                  uint8_t* dst, int dst_stride) {
  assert(x0 >= 0 && y0 >= 0 && x0 + w <= layout.width && y0 + h <= layout.height);
  for (int y = 0; y < h; ++y) {
    const uint8_t* row = frame + static_cast<long>(y0 + y) * layout.stride_bytes;
    uint8_t* out = dst + static_cast<long>(y) * dst_stride;
    switch (layout.format) {
      case PixelFormat::kGrey:
      case PixelFormat::kNv12:
        std::memcpy(out, row + x0, static_cast<size_t>(w));
        break;
      case PixelFormat::kYuyv:  // Y0 U Y1 V
        every_second_byte(row + 2 * x0, w, out);
        break;
      case PixelFormat::kUyvy:  // U Y0 V Y1
        every_second_byte(row + 2 * x0 + 1, w, out);
        break;
    }
  }
}

}  // namespace xfeat::capture
