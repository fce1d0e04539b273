// Pixel format -> 8-bit grey: the grey image is the luma (Y) samples, bit for bit. Planar formats
// (GREY, NV12) already hold luma as a strided plane and are viewed in place; packed 4:2:2 formats
// (YUYV, UYVY) interleave chroma and are copied out.
#pragma once

#include <cstdint>

#include "platform/capture/pixel_format.h"
#include "xfeat/gray_image.h"

namespace xfeat::capture {

// True when luma is a plane that luma_plane_view can borrow without copying.
bool luma_is_plane(PixelFormat format);

// The whole luma plane of a GREY or NV12 frame, borrowed from `frame`. Only for luma_is_plane().
image::GrayView luma_plane_view(const FrameLayout& layout, const uint8_t* frame);

// Copies luma of the window [x0, x0 + w) x [y0, y0 + h) of `frame` (any format) into dst, whose
// rows are dst_stride bytes apart. The window must lie inside the frame; nothing is allocated.
void extract_luma(const FrameLayout& layout, const uint8_t* frame, int x0, int y0, int w, int h,
                  uint8_t* dst, int dst_stride);

}  // namespace xfeat::capture
