// libFuzzer entry point for image decoding through the project's own entry point,
// io::decode_gray_image: the format from the first bytes, then libpng, libjpeg-turbo (with EXIF
// orientation) or the PNM decoder, each with its size checks. Errors are the decoder rejecting
// bad input; a crash, sanitizer report or leak is a bug.
#include <cstddef>
#include <cstdint>

#include "platform/io/image_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  xfeat::io::ImageLimits limits;
  limits.max_pixels = 1 << 22;  // 4 Mpixel: the checks are the same, each input stays fast
  xfeat::image::GrayImage out;
  (void)xfeat::io::decode_gray_image(data, size, "fuzz-input", limits, &out);
  return 0;
}
