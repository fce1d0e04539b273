// Colour-to-grey rules of OpenCV's imread(IMREAD_GRAYSCALE). They differ by decoder, and a one
// level difference moves keypoints, so each format uses the rule its OpenCV decoder uses.
#pragma once

#include <cstdint>

namespace xfeat::io {

// PPM decoder: cvtColor's BGR2GRAY fixed point, 14 bits, rounded.
inline uint8_t rgb_to_gray_cvtcolor(uint8_t r, uint8_t g, uint8_t b) {
  return static_cast<uint8_t>((r * 4899 + g * 9617 + b * 1868 + (1 << 13)) >> 14);
}

// PNG: OpenCV asks libpng for png_set_rgb_to_gray(0.299, 0.587). libpng turns the coefficients
// into 15-bit integers by truncation (9797, 19234, blue = 32768 - both = 3737) and, for 8-bit
// files without gamma information, truncates the sum.
inline uint8_t rgb_to_gray_libpng8(uint8_t r, uint8_t g, uint8_t b) {
  return static_cast<uint8_t>((r * 9797u + g * 19234u + b * 3737u) >> 15);
}

// 16-bit PNG: libpng converts at 16 bits with rounding, then OpenCV's strip_16 keeps the high byte.
inline uint8_t rgb_to_gray_libpng16(uint16_t r, uint16_t g, uint16_t b) {
  const uint32_t gray16 = (r * 9797u + g * 19234u + b * 3737u + 16384u) >> 15;
  return static_cast<uint8_t>(gray16 >> 8);
}

}  // namespace xfeat::io
