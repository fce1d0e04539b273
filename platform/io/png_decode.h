// PNG decoding to 8-bit grey through libpng, with the transformations OpenCV's imread(path,
// IMREAD_GRAYSCALE) asks libpng for, so the pixels are the reference pipeline's exactly:
//   16-bit samples: png_set_strip_16 (the high byte, after the grey conversion below);
//   alpha: png_set_strip_alpha (dropped, never composited); palette: png_set_palette_to_rgb;
//   1/2/4-bit grey: expanded to 8 bits;
//   colour -> grey: png_set_rgb_to_gray(0.299, 0.587), which libpng computes as
//     (R*9797 + G*19234 + B*3737) >> 15 on the stored values (truncated for 8-bit files, rounded
//     at 16 bits for 16-bit files), or, when the file declares a non-linear encoding (an sRGB or
//     a standard sRGB iCCP chunk, or gAMA far from 1.0), the same weights in linear light through
//     libpng's gamma tables (which moves colours by tens of levels; grey pixels pass through).
// Untrusted input: the declared size is checked against ImageLimits before any pixel buffer
// exists, libpng's own limits bound ancillary chunks, and libpng's errors come back as a Status.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "xfeat/image_limits.h"
#include "xfeat/gray_image.h"
#include "xfeat/status.h"

namespace xfeat::io {

// The 8-byte PNG signature.
bool looks_like_png(const uint8_t* data, size_t size);

// `name` only labels error messages ("NAME: cannot decode PNG: REASON"). *out is written only on
// success.
Status decode_png_gray(const uint8_t* data, size_t size, const std::string& name,
                       const ImageLimits& limits, image::GrayImage* out);

}  // namespace xfeat::io
