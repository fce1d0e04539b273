// Image files in and out. Reading gives the 8-bit grey frame that OpenCV's
// cv2.imread(path, cv2.IMREAD_GRAYSCALE) gives, which is what the reference pipeline feeds XFeat:
//
//   PGM / PPM  (P2, P3, P5, P6; 8- or 16-bit)  own decoder, OpenCV's rules (see pnm_decode.h)
//   PNG        (grey, grey+alpha, RGB, RGBA, palette; 1-16 bit)  stb_image
//              colour -> grey as libpng does for OpenCV: (R*9797 + G*19234 + B*3737) >> 15;
//              16-bit: the same at 16 bits, rounded, then the high byte; with an sRGB chunk or a
//              non-linear gAMA, libpng's linear-light tables (png_gamma.h); alpha is dropped
//   JPEG       (baseline and progressive)  stb_image; grey = the decoded luma (Y) plane, which is
//              also what libjpeg hands OpenCV for IMREAD_GRAYSCALE; EXIF orientation applied
//
// The format is recognised from the file's first bytes, not its name. Checked against OpenCV 4.6:
// PNG and PNM give identical pixels. Known differences: JPEG pixels can differ by one level (stb
// and libjpeg-turbo round their IDCTs differently; ~0.1% of pixels); a PNG whose iCCP chunk
// embeds one of the standard sRGB profiles is converted without gamma (libpng recognises those
// profiles as sRGB); CMYK and Adobe-RGB JPEGs use stb_image's own grey rule.
#pragma once

#include <cstdint>
#include <string>

#include "xfeat/gray_image.h"
#include "xfeat/status.h"

namespace xfeat::io {

// On failure the message names the file and the reason (missing, empty, truncated, not an image,
// decoder's reason); *out is written only on success.
Status read_gray_image(const std::string& path, image::GrayImage* out);

// Binary 8-bit PGM (P5, maxval 255). Written to a temporary name and renamed.
Status write_pgm(const std::string& path, image::GrayView img);

// 8-bit RGB PNG from w*h*3 interleaved bytes (rows packed). Written to a temporary name and
// renamed.
Status write_png_rgb(const std::string& path, const uint8_t* rgb, int w, int h);

}  // namespace xfeat::io
