// Colour-to-grey rules of OpenCV's imread(IMREAD_GRAYSCALE) that this project computes itself.
// They differ by decoder, and a one level difference moves keypoints, so each format uses the rule
// its OpenCV decoder uses. PNG's rule is libpng's own and is applied by libpng (png_decode.h).
#pragma once

#include <cstdint>

namespace xfeat::io {

// PPM decoder: cvtColor's BGR2GRAY fixed point, 14 bits, rounded.
inline uint8_t rgb_to_gray_cvtcolor(uint8_t r, uint8_t g, uint8_t b) {
  return static_cast<uint8_t>((r * 4899 + g * 9617 + b * 1868 + (1 << 13)) >> 14);
}

// CMYK JPEG (as libjpeg hands it over, Adobe's inverted samples): OpenCV's
// icvCvt_CMYK2Gray_8u_C4C1R turns each ink into its colour channel, then applies the rule above.
inline uint8_t cmyk_to_gray_opencv(uint8_t c, uint8_t m, uint8_t y, uint8_t k) {
  const auto channel = [k](int ink) { return static_cast<uint8_t>(k - ((255 - ink) * k >> 8)); };
  return rgb_to_gray_cvtcolor(channel(c), channel(m), channel(y));
}

}  // namespace xfeat::io
