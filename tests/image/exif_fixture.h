// A header-only JPEG stream carrying an EXIF Orientation tag, for the orientation parser's tests
// and fuzz seeds: SOI, a tiny APP0, APP1 "Exif" with a one-entry IFD0, SOS, EOI. The parser only
// walks marker segments, so no image data is needed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace xfeat::testing {

inline std::vector<uint8_t> jpeg_header_with_orientation(int orientation, bool little_endian) {
  const uint8_t o = static_cast<uint8_t>(orientation);
  // TIFF header (byte order, 42, IFD0 at 8), one entry: tag 0x0112, type SHORT, count 1, value.
  const std::vector<uint8_t> tiff =
      little_endian
          ? std::vector<uint8_t>{'I', 'I', 42, 0, 8, 0, 0, 0, 1, 0, 0x12, 0x01, 3,
                                 0,   1,   0,  0, 0, o, 0, 0, 0, 0, 0,    0,    0}
          : std::vector<uint8_t>{'M', 'M', 0, 42, 0, 0, 0, 8, 0, 1, 0x01, 0x12, 0,
                                 3,   0,   0, 0,  1, 0, o, 0, 0, 0, 0,    0,    0};
  const size_t length = 2 + 6 + tiff.size();  // length field, "Exif\0\0", TIFF
  std::vector<uint8_t> jpeg = {0xFF, 0xD8, 0xFF, 0xE0, 0, 4, 0, 0,  // SOI, a tiny APP0 first
                               0xFF, 0xE1, uint8_t(length >> 8), uint8_t(length),
                               'E', 'x', 'i', 'f', 0, 0};
  for (uint8_t b : tiff) jpeg.push_back(b);  // byte by byte: see test_image_file.cc's append
  for (uint8_t b : {0xFF, 0xDA, 0, 2, 0xFF, 0xD9}) jpeg.push_back(b);
  return jpeg;
}

}  // namespace xfeat::testing
