// How large an image file may be before anything is allocated for it. Images come from users,
// cameras and the network, so every decoder checks the size its header declares against these
// limits first, and a file is read only up to a size such an image can need.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "xfeat/status.h"

namespace xfeat::io {

// 64 Mpixel (67,108,864 pixels, 8192 x 8192): eight times a 4K camera frame, 64 MB as 8-bit
// grey. Each side is also at most 65535 (JPEG's own limit), which bounds a decoder's row buffers.
constexpr int64_t kMaxImagePixels = int64_t{64} << 20;
constexpr int64_t kMaxImageSide = 65535;

struct ImageLimits {
  int64_t max_pixels = kMaxImagePixels;  // width * height; lower it, never raise it past the default

  // The largest file an image of max_pixels can be stored in: 16-bit RGBA without compression
  // (8 bytes a pixel) plus room for metadata. Larger files are refused before they are read.
  size_t max_file_bytes() const { return static_cast<size_t>(max_pixels) * 8 + (size_t{16} << 20); }
};

// Ok when 0 < width, height <= kMaxImageSide and width * height <= limits.max_pixels (and the
// limit itself is within 1..kMaxImagePixels); otherwise an error naming `name`, the size and the limit.
Status check_image_size(int64_t width, int64_t height, const ImageLimits& limits,
                        const std::string& name);

}  // namespace xfeat::io
