// EXIF orientation of JPEG files. OpenCV's imread turns a JPEG upright by its EXIF Orientation
// tag (unless IMREAD_IGNORE_ORIENTATION), so phone photos read here must be turned the same way.
#pragma once

#include <cstddef>
#include <cstdint>

#include "xfeat/gray_image.h"

namespace xfeat::io {

// The Orientation tag (1..8) of a JPEG's first Exif APP1 segment; 1 (as stored) when there is none
// or the segment is malformed.
int jpeg_exif_orientation(const uint8_t* data, size_t size);

// Applies orientation 1..8 as OpenCV's ApplyExifOrientation does (2: mirror, 3: rotate 180,
// 4: flip vertically, 5: transpose, 6: rotate 90 clockwise, 7: transverse, 8: rotate 90
// counter-clockwise). Other values leave the image as it is.
void apply_exif_orientation(int orientation, image::GrayImage* img);

}  // namespace xfeat::io
