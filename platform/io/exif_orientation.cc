#include "platform/io/exif_orientation.h"

#include <cstring>
#include <utility>
#include <vector>

namespace xfeat::io {
namespace {

constexpr int kOrientationTag = 0x0112;
constexpr int kTypeShort = 3;

// TIFF stores numbers in the byte order its header declares.
struct TiffReader {
  const uint8_t* base;
  size_t size;
  bool little_endian;

  bool u16(size_t at, int* v) const {
    if (at + 2 > size) return false;
    *v = little_endian ? base[at] | base[at + 1] << 8 : base[at] << 8 | base[at + 1];
    return true;
  }
  bool u32(size_t at, uint32_t* v) const {
    if (at + 4 > size) return false;
    const uint8_t* p = base + at;
    *v = little_endian
             ? (uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24)
             : (uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]));
    return true;
  }
};

// Orientation from a TIFF block (the Exif payload after "Exif\0\0"), or 1.
int orientation_from_tiff(const uint8_t* tiff, size_t size) {
  if (size < 8) return 1;
  TiffReader r{tiff, size, false};
  if (tiff[0] == 'I' && tiff[1] == 'I') {
    r.little_endian = true;
  } else if (!(tiff[0] == 'M' && tiff[1] == 'M')) {
    return 1;
  }
  int magic = 0;
  uint32_t ifd0 = 0;
  if (!r.u16(2, &magic) || magic != 42 || !r.u32(4, &ifd0)) return 1;
  int entries = 0;
  if (!r.u16(ifd0, &entries)) return 1;
  for (int i = 0; i < entries; ++i) {
    const size_t entry = ifd0 + 2 + 12 * static_cast<size_t>(i);
    int tag = 0, type = 0, value = 0;
    if (!r.u16(entry, &tag) || !r.u16(entry + 2, &type)) return 1;
    if (tag != kOrientationTag) continue;
    if (type != kTypeShort || !r.u16(entry + 8, &value)) return 1;
    return value >= 1 && value <= 8 ? value : 1;
  }
  return 1;
}

}  // namespace

int jpeg_exif_orientation(const uint8_t* data, size_t size) {
  if (size < 4 || data[0] != 0xFF || data[1] != 0xD8) return 1;
  size_t at = 2;
  // Walk the marker segments before the image data; Exif lives in APP1 (FFE1).
  while (at + 4 <= size && data[at] == 0xFF) {
    const int marker = data[at + 1];
    if (marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01 || marker == 0xFF) {
      at += marker == 0xFF ? 1 : 2;  // fill bytes and parameterless markers
      continue;
    }
    if (marker == 0xDA || marker == 0xD9) break;  // start of scan / end of image
    const size_t length = static_cast<size_t>(data[at + 2]) << 8 | data[at + 3];
    if (length < 2 || at + 2 + length > size) break;
    const uint8_t* payload = data + at + 4;
    const size_t payload_size = length - 2;
    if (marker == 0xE1 && payload_size >= 6 && std::memcmp(payload, "Exif\0\0", 6) == 0)
      return orientation_from_tiff(payload + 6, payload_size - 6);
    at += 2 + length;
  }
  return 1;
}

void apply_exif_orientation(int orientation, image::GrayImage* img) {
  if (orientation < 2 || orientation > 8) return;
  const int w = img->width, h = img->height;
  const bool transposes = orientation >= 5;
  const int out_w = transposes ? h : w;
  const int out_h = transposes ? w : h;
  // Orientations 5..8 are a transpose followed by 1..4's flips; the flips act on the result.
  const bool flip_x = orientation == 2 || orientation == 3 || orientation == 6 || orientation == 7;
  const bool flip_y = orientation == 3 || orientation == 4 || orientation == 7 || orientation == 8;
  std::vector<uint8_t> out(img->pixels.size());
  for (int y = 0; y < out_h; ++y) {
    const int ty = flip_y ? out_h - 1 - y : y;  // coordinates before the flips
    for (int x = 0; x < out_w; ++x) {
      const int tx = flip_x ? out_w - 1 - x : x;
      const int sx = transposes ? ty : tx;  // transpose: (tx, ty) <- source (ty, tx)
      const int sy = transposes ? tx : ty;
      out[static_cast<size_t>(y) * out_w + x] = img->pixels[static_cast<size_t>(sy) * w + sx];
    }
  }
  img->width = out_w;
  img->height = out_h;
  img->pixels = std::move(out);
}

}  // namespace xfeat::io
