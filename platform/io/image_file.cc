#include "platform/io/image_file.h"

#include <cstdio>
#include <vector>

#include "platform/io/atomic_write.h"
#include "platform/io/exif_orientation.h"
#include "platform/io/jpeg_decode.h"
#include "platform/io/png_decode.h"
#include "platform/io/png_encode.h"
#include "platform/io/pnm_decode.h"
#include "platform/io/regular_file.h"

namespace xfeat::io {

Status decode_gray_image(const uint8_t* data, size_t size, const std::string& name,
                         const ImageLimits& limits, image::GrayImage* out) {
  if (size == 0) return Status::error("%s: empty file", name.c_str());
  if (looks_like_png(data, size)) return decode_png_gray(data, size, name, limits, out);
  if (looks_like_jpeg(data, size)) {
    Status s = decode_jpeg_gray(data, size, name, limits, out);
    if (s) apply_exif_orientation(jpeg_exif_orientation(data, size), out);
    return s;
  }
  if (looks_like_pnm(data, size)) return decode_pnm_gray(data, size, name, limits, out);
  return Status::error("%s: not a PNG, JPEG, PGM or PPM file (unrecognised first bytes)",
                       name.c_str());
}

Status read_gray_image(const std::string& path, image::GrayImage* out, const ImageLimits& limits) {
  std::vector<uint8_t> bytes;
  Status s = read_regular_file(path, limits.max_file_bytes(), &bytes);
  if (!s) return s;
  return decode_gray_image(bytes.data(), bytes.size(), path, limits, out);
}

Status write_pgm(const std::string& path, image::GrayView img) {
  if (img.data == nullptr || img.width <= 0 || img.height <= 0 || img.stride_bytes < img.width)
    return Status::error("cannot write %s: invalid image %dx%d (stride %d)", path.c_str(),
                         img.width, img.height, img.stride_bytes);
  char header[64];
  const int header_size =
      std::snprintf(header, sizeof header, "P5\n%d %d\n255\n", img.width, img.height);
  std::vector<uint8_t> file(header, header + header_size);
  file.reserve(file.size() + static_cast<size_t>(img.width) * img.height);
  for (int y = 0; y < img.height; ++y) file.insert(file.end(), img.row(y), img.row(y) + img.width);
  return write_file_atomically(path, file.data(), file.size());
}

Status write_png_rgb(const std::string& path, const uint8_t* rgb, int w, int h) {
  std::vector<uint8_t> png;
  Status s = encode_png(rgb, w, h, 3, path, &png);
  if (!s) return s;
  return write_file_atomically(path, png.data(), png.size());
}

}  // namespace xfeat::io
