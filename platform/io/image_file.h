// Image files in and out. Reading gives the 8-bit grey frame that OpenCV's
// cv2.imread(path, cv2.IMREAD_GRAYSCALE) gives, which is what the reference pipeline feeds XFeat:
//
//   PGM / PPM  (P2, P3, P5, P6; 8- or 16-bit)  own decoder, OpenCV's rules (see pnm_decode.h)
//   PNG        (grey, grey+alpha, RGB, RGBA, palette; 1-16 bit)  libpng, with OpenCV's libpng
//              transformations (see png_decode.h): colour -> grey (R*9797 + G*19234 + B*3737) >> 15,
//              in linear light when the file declares sRGB or a gamma; alpha dropped
//   JPEG       (baseline and progressive)  libjpeg-turbo, as OpenCV (see jpeg_decode.h): grey =
//              the decoded luma (Y) plane; EXIF orientation applied
//
// The format is recognised from the file's first bytes, not its name. Checked against OpenCV 4.6
// (tests/image/test_golden_inputs.cc): PNG, PNM and JPEG give identical pixels.
//
// Images are untrusted input. Only regular files are read (a FIFO, device or directory is an
// error at once, never a wait); a file is refused before it is read when it is larger than an
// image within the limits can be (ImageLimits::max_file_bytes); each decoder checks the size its
// header declares against ImageLimits (64 Mpixel by default, 65535 per side) before allocating
// pixels. Errors name the file and the limit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "xfeat/image_limits.h"
#include "xfeat/gray_image.h"
#include "xfeat/status.h"

namespace xfeat::io {

// On failure the message names the file and the reason (missing, not a regular file, too large,
// empty, truncated, not an image, over the size limit, decoder's reason); *out is written only on
// success.
Status read_gray_image(const std::string& path, image::GrayImage* out,
                       const ImageLimits& limits = ImageLimits{});

// The same from bytes in memory (the format from the first bytes); `name` labels the messages.
// This is the entry point the decoders are fuzzed through.
Status decode_gray_image(const uint8_t* data, size_t size, const std::string& name,
                         const ImageLimits& limits, image::GrayImage* out);

// Binary 8-bit PGM (P5, maxval 255). Written to a temporary name and renamed.
Status write_pgm(const std::string& path, image::GrayView img);

// 8-bit RGB PNG from w*h*3 interleaved bytes (rows packed). Written to a temporary name and
// renamed.
Status write_png_rgb(const std::string& path, const uint8_t* rgb, int w, int h);

}  // namespace xfeat::io
