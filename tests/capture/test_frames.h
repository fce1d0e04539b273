// Synthetic camera frames with known luma, written in any PixelFormat, so a test can check that a
// source hands out exactly the Y samples. Chroma bytes are set to values luma never takes at the
// same position, so reading a chroma byte as luma shows up as a mismatch.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "platform/capture/pixel_format.h"

namespace xfeat::capture::testing {

inline uint8_t luma_at(int x, int y, uint64_t frame) {
  return static_cast<uint8_t>((x + 3 * y + 11 * frame) & 0xff);
}
inline uint8_t chroma_at(int x, int y) { return static_cast<uint8_t>(0x80 ^ ((x * 7 + y * 5) & 0x3f) ^ 0x40); }

// Writes frame number `frame` of w x h into dst laid out as `format` with `stride` bytes per row
// (of the first plane; NV12's UV plane follows the Y plane with the same stride).
inline void write_frame(PixelFormat format, int w, int h, int stride, uint64_t frame, uint8_t* dst) {
  for (int y = 0; y < h; ++y) {
    uint8_t* row = dst + static_cast<size_t>(y) * stride;
    for (int x = 0; x < w; ++x) {
      switch (format) {
        case PixelFormat::kGrey:
        case PixelFormat::kNv12:
          row[x] = luma_at(x, y, frame);
          break;
        case PixelFormat::kYuyv:
          row[2 * x] = luma_at(x, y, frame);
          row[2 * x + 1] = chroma_at(x, y);
          break;
        case PixelFormat::kUyvy:
          row[2 * x] = chroma_at(x, y);
          row[2 * x + 1] = luma_at(x, y, frame);
          break;
      }
    }
  }
  if (format == PixelFormat::kNv12) {
    uint8_t* uv = dst + static_cast<size_t>(h) * stride;
    for (int y = 0; y < h / 2; ++y) {
      for (int x = 0; x < w; ++x) uv[static_cast<size_t>(y) * stride + x] = chroma_at(x, y);
    }
  }
}

// The luma plane of frame `frame`, packed (stride = w).
inline std::vector<uint8_t> expected_luma(int w, int h, uint64_t frame) {
  std::vector<uint8_t> out(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) out[static_cast<size_t>(y) * w + x] = luma_at(x, y, frame);
  }
  return out;
}

}  // namespace xfeat::capture::testing
