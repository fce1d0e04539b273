// JPEG decoding to 8-bit grey through libjpeg-turbo, as OpenCV's imread(path, IMREAD_GRAYSCALE)
// decodes (OpenCV uses libjpeg-turbo too, so the pixels are the reference pipeline's exactly):
//   YCbCr and grey files: libjpeg's JCS_GRAYSCALE output, i.e. the luma (Y) plane (an RGB file:
//   libjpeg's own RGB -> grey); default (JDCT_ISLOW) IDCT;
//   CMYK/YCCK files: decoded as CMYK, then OpenCV's CMYK -> grey rule (gray_conversion.h);
//   the EXIF Orientation tag is applied afterwards (exif_orientation.h).
// Untrusted input: the declared size is checked against ImageLimits before decompression starts,
// libjpeg's working memory is capped, a progressive file may have at most 500 scans, libjpeg's
// errors come back as a Status, and data that ends early is an error ("truncated JPEG data")
// rather than libjpeg's grey fill.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "xfeat/image_limits.h"
#include "xfeat/gray_image.h"
#include "xfeat/status.h"

namespace xfeat::io {

// SOI followed by a marker: FF D8 FF.
bool looks_like_jpeg(const uint8_t* data, size_t size);

// `name` only labels error messages ("NAME: cannot decode JPEG: REASON"). *out is written only on
// success. EXIF orientation is not applied here (decode_gray_image does it).
Status decode_jpeg_gray(const uint8_t* data, size_t size, const std::string& name,
                        const ImageLimits& limits, image::GrayImage* out);

}  // namespace xfeat::io
