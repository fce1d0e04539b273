// PGM/PPM decoding (P2, P3, P5, P6) to 8-bit grey, with the rules of OpenCV's
// imread(IMREAD_GRAYSCALE), so frames read here equal the reference pipeline's:
//  - binary 8-bit samples (maxval <= 255) are taken as stored; OpenCV does not rescale them by
//    maxval, and neither does this;
//  - ASCII 8-bit samples are clamped to maxval, then scaled by v * 255 / maxval (truncating);
//  - 16-bit samples (maxval > 255, binary big-endian or ASCII) keep their high byte, v >> 8, also
//    without rescaling by maxval (a 12-bit PGM therefore reads dark, exactly as in OpenCV);
//  - colour (P3/P6) becomes grey by cvtColor's fixed point (R*4899 + G*9617 + B*1868 + 8192) >> 14.
// '#' comments may appear anywhere in the header. PBM bitmaps (P1/P4) and PAM (P7) are refused.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "xfeat/gray_image.h"
#include "xfeat/status.h"

namespace xfeat::io {

// True if `data` starts like a PNM file ('P', a digit 1-6, whitespace), the test OpenCV uses.
bool looks_like_pnm(const uint8_t* data, size_t size);

// `name` only labels error messages. *out is written only on success.
Status decode_pnm_gray(const uint8_t* data, size_t size, const std::string& name,
                       image::GrayImage* out);

}  // namespace xfeat::io
