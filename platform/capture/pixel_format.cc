#include "platform/capture/pixel_format.h"

#include <linux/videodev2.h>
#include <strings.h>

#include <initializer_list>

#include "xfeat/image_limits.h"

namespace xfeat::capture {

const char* pixel_format_name(PixelFormat format) {
  switch (format) {
    case PixelFormat::kGrey: return "GREY";
    case PixelFormat::kYuyv: return "YUYV";
    case PixelFormat::kUyvy: return "UYVY";
    case PixelFormat::kNv12: return "NV12";
  }
  return "?";
}

Status parse_pixel_format(const char* name, PixelFormat* out) {
  struct Alias {
    const char* name;
    PixelFormat format;
  };
  static constexpr Alias kAliases[] = {
      {"GREY", PixelFormat::kGrey}, {"GRAY", PixelFormat::kGrey}, {"Y8", PixelFormat::kGrey},
      {"YUYV", PixelFormat::kYuyv}, {"UYVY", PixelFormat::kUyvy}, {"NV12", PixelFormat::kNv12},
  };
  for (const Alias& a : kAliases) {
    if (strcasecmp(name, a.name) == 0) {
      *out = a.format;
      return Status::ok();
    }
  }
  return Status::error("unknown pixel format '%s' (expected GREY, YUYV, UYVY or NV12)", name);
}

uint32_t pixel_format_fourcc(PixelFormat format) {
  switch (format) {
    case PixelFormat::kGrey: return V4L2_PIX_FMT_GREY;
    case PixelFormat::kYuyv: return V4L2_PIX_FMT_YUYV;
    case PixelFormat::kUyvy: return V4L2_PIX_FMT_UYVY;
    case PixelFormat::kNv12: return V4L2_PIX_FMT_NV12;
  }
  return 0;
}

bool fourcc_to_pixel_format(uint32_t fourcc, PixelFormat* out) {
  for (PixelFormat f : {PixelFormat::kGrey, PixelFormat::kYuyv, PixelFormat::kUyvy, PixelFormat::kNv12}) {
    if (pixel_format_fourcc(f) == fourcc) {
      *out = f;
      return true;
    }
  }
  return false;
}

FourccText fourcc_text(uint32_t fourcc) {
  FourccText t;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((fourcc >> (8 * i)) & 0xff);
    t.text[i] = (c >= 0x20 && c < 0x7f) ? c : '.';
  }
  t.text[4] = '\0';
  return t;
}

Status packed_frame_layout(PixelFormat format, int width, int height, FrameLayout* out) {
  if (width <= 0 || height <= 0) {
    return Status::error("frame size %dx%d is not positive", width, height);
  }
  // The same bound as image files, before any frame buffer is sized from it.
  if (width > io::kMaxImageSide || height > io::kMaxImageSide ||
      static_cast<int64_t>(width) * height > io::kMaxImagePixels) {
    return Status::error("frame size %dx%d exceeds the limit of %lld pixels (at most %lld per side)",
                         width, height, static_cast<long long>(io::kMaxImagePixels),
                         static_cast<long long>(io::kMaxImageSide));
  }
  const size_t pixels = static_cast<size_t>(width) * height;
  FrameLayout layout;
  layout.format = format;
  layout.width = width;
  layout.height = height;
  switch (format) {
    case PixelFormat::kGrey:
      layout.stride_bytes = width;
      layout.frame_bytes = pixels;
      break;
    case PixelFormat::kYuyv:
    case PixelFormat::kUyvy:
      // One U and one V per two pixels: a row holds whole pixel pairs.
      if (width % 2 != 0) return Status::error("%s needs an even width, got %d", pixel_format_name(format), width);
      layout.stride_bytes = 2 * width;
      layout.frame_bytes = 2 * pixels;
      break;
    case PixelFormat::kNv12:
      if (width % 2 != 0 || height % 2 != 0) {
        return Status::error("NV12 needs an even width and height, got %dx%d", width, height);
      }
      layout.stride_bytes = width;
      layout.frame_bytes = pixels + pixels / 2;
      break;
  }
  *out = layout;
  return Status::ok();
}

size_t luma_bytes_needed(const FrameLayout& layout) {
  const size_t row_bytes = (layout.format == PixelFormat::kYuyv || layout.format == PixelFormat::kUyvy)
                               ? 2 * static_cast<size_t>(layout.width)
                               : static_cast<size_t>(layout.width);
  return static_cast<size_t>(layout.stride_bytes) * (layout.height - 1) + row_bytes;
}

}  // namespace xfeat::capture
