// A deterministic textured 8-bit frame for the XFeat* tests that need no golden image.
#pragma once

#include <cstdint>

#include "xfeat/gray_image.h"

namespace xfeat::testing {

inline image::GrayImage textured_frame(int w, int h, uint32_t seed = 12345) {
  image::GrayImage img;
  img.width = w;
  img.height = h;
  img.pixels.resize(static_cast<size_t>(w) * h);
  uint32_t state = seed;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      state = state * 1664525u + 1013904223u;
      const int checker = (((x + y / 3) / 21 + y / 17) & 1) ? 170 : 70;
      img.pixels[static_cast<size_t>(y) * w + x] = static_cast<uint8_t>(checker + (state >> 27));
    }
  return img;
}

}  // namespace xfeat::testing
