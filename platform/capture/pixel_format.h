// The camera pixel formats a frame source accepts. All of them carry an 8-bit luma (Y) sample per
// pixel, and luma is the grey frame XFeat sees (BT.601 "Y" is what OpenCV's grey conversion of a
// YUV frame keeps too), so converting to grey never touches chroma.
#pragma once

#include <cstddef>
#include <cstdint>

#include "xfeat/status.h"

namespace xfeat::capture {

enum class PixelFormat {
  kGrey,  // V4L2 GREY / libcamera R8: one luma byte per pixel
  kYuyv,  // packed 4:2:2, Y0 U Y1 V: luma at even bytes
  kUyvy,  // packed 4:2:2, U Y0 V Y1: luma at odd bytes
  kNv12,  // planar 4:2:0: a full-size Y plane, then interleaved half-size UV (also YUV420's Y plane)
};

// Upper-case name as used in URIs and V4L2 ("GREY", "YUYV", "UYVY", "NV12").
const char* pixel_format_name(PixelFormat format);

// Case-insensitive; "GRAY" and "Y8" are accepted for GREY. Error names the accepted formats.
Status parse_pixel_format(const char* name, PixelFormat* out);

// V4L2 fourcc <-> format. fourcc_to_pixel_format returns false for formats we cannot convert.
uint32_t pixel_format_fourcc(PixelFormat format);
bool fourcc_to_pixel_format(uint32_t fourcc, PixelFormat* out);

// Four printable characters of a fourcc ("MJPG"), for messages; non-printable bytes become '.'.
struct FourccText {
  char text[5];
};
FourccText fourcc_text(uint32_t fourcc);

// Where luma lives in one frame and how many bytes the whole frame needs.
struct FrameLayout {
  PixelFormat format = PixelFormat::kGrey;
  int width = 0;
  int height = 0;
  int stride_bytes = 0;    // bytes between rows of the (first) plane
  size_t frame_bytes = 0;  // all planes, as the frame is stored in a file or buffer
};

// Tightly packed layout (no row padding), as ffmpeg `-f rawvideo` writes it. Errors when the
// size is not positive or is odd where the format subsamples chroma (YUYV/UYVY width, NV12 both).
Status packed_frame_layout(PixelFormat format, int width, int height, FrameLayout* out);

// Bytes a buffer must hold for luma of `layout` to be read (the last row need not be padded).
size_t luma_bytes_needed(const FrameLayout& layout);

}  // namespace xfeat::capture
