// libFuzzer entry point for the EXIF orientation parser (JPEG marker walk, TIFF IFD0), and the
// orientation it finds applied to a small image.
#include <cstddef>
#include <cstdint>

#include "platform/io/exif_orientation.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const int orientation = xfeat::io::jpeg_exif_orientation(data, size);
  xfeat::image::GrayImage img{3, 2, {1, 2, 3, 4, 5, 6}};
  xfeat::io::apply_exif_orientation(orientation, &img);
  if (img.pixels.size() != 6u || img.width * img.height != 6) __builtin_trap();
  return 0;
}
