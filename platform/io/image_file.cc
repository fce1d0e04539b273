#include "platform/io/image_file.h"

// Debian's libstb.so contains the stb_image and stb_image_write implementations, so no
// STB_IMAGE_IMPLEMENTATION here (defining it would duplicate their symbols).
#include <stb_image.h>
#include <stb_image_write.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "platform/io/atomic_write.h"
#include "platform/io/exif_orientation.h"
#include "platform/io/gray_conversion.h"
#include "platform/io/png_gamma.h"
#include "platform/io/pnm_decode.h"

namespace xfeat::io {
namespace {

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

Status read_whole_file(const std::string& path, std::vector<uint8_t>* bytes) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return Status::error("cannot open %s: %s", path.c_str(), std::strerror(errno));
  bytes->clear();
  uint8_t chunk[1 << 16];
  size_t got = 0;
  while ((got = std::fread(chunk, 1, sizeof chunk, f)) > 0)
    bytes->insert(bytes->end(), chunk, chunk + got);
  const bool failed = std::ferror(f) != 0;
  const int read_errno = errno;
  std::fclose(f);
  if (failed) return Status::error("cannot read %s: %s", path.c_str(), std::strerror(read_errno));
  return Status::ok();
}

bool looks_like_png(const std::vector<uint8_t>& b) {
  static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  return b.size() >= 8 && std::memcmp(b.data(), kSignature, 8) == 0;
}

bool looks_like_jpeg(const std::vector<uint8_t>& b) {
  return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

const char* stb_reason() {
  const char* reason = stbi_failure_reason();
  return reason ? reason : "unknown error";
}

Status decode_png(const std::vector<uint8_t>& bytes, const std::string& path,
                  image::GrayImage* out) {
  const int size = static_cast<int>(bytes.size());
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes.data(), size, &w, &h, &channels))
    return Status::error("%s: cannot decode PNG: %s", path.c_str(), stb_reason());
  const bool wide = stbi_is_16_bit_from_memory(bytes.data(), size) != 0;

  const PngGrayGamma gamma(bytes.data(), bytes.size());
  image::GrayImage img;
  if (wide) {
    std::unique_ptr<uint16_t, StbFree> px(
        stbi_load_16_from_memory(bytes.data(), size, &w, &h, &channels, 0));
    if (!px) return Status::error("%s: cannot decode PNG: %s", path.c_str(), stb_reason());
    img.width = w;
    img.height = h;
    img.pixels.resize(static_cast<size_t>(w) * h);
    const uint16_t* p = px.get();
    for (size_t i = 0; i < img.pixels.size(); ++i, p += channels)
      img.pixels[i] =
          channels >= 3 ? gamma.to_gray(p[0], p[1], p[2]) : static_cast<uint8_t>(p[0] >> 8);
  } else {
    std::unique_ptr<uint8_t, StbFree> px(
        stbi_load_from_memory(bytes.data(), size, &w, &h, &channels, 0));
    if (!px) return Status::error("%s: cannot decode PNG: %s", path.c_str(), stb_reason());
    img.width = w;
    img.height = h;
    img.pixels.resize(static_cast<size_t>(w) * h);
    const uint8_t* p = px.get();
    for (size_t i = 0; i < img.pixels.size(); ++i, p += channels)
      img.pixels[i] = channels >= 3 ? gamma.to_gray(p[0], p[1], p[2]) : p[0];
  }
  *out = std::move(img);
  return Status::ok();
}

Status decode_jpeg(const std::vector<uint8_t>& bytes, const std::string& path,
                   image::GrayImage* out) {
  int w = 0, h = 0, channels = 0;
  // Asking for one channel makes stb_image decode only the luma plane of a YCbCr JPEG.
  std::unique_ptr<uint8_t, StbFree> px(
      stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &channels, 1));
  if (!px) return Status::error("%s: cannot decode JPEG: %s", path.c_str(), stb_reason());
  image::GrayImage img;
  img.width = w;
  img.height = h;
  img.pixels.assign(px.get(), px.get() + static_cast<size_t>(w) * h);
  apply_exif_orientation(jpeg_exif_orientation(bytes.data(), bytes.size()), &img);
  *out = std::move(img);
  return Status::ok();
}

}  // namespace

Status read_gray_image(const std::string& path, image::GrayImage* out) {
  std::vector<uint8_t> bytes;
  Status read = read_whole_file(path, &bytes);
  if (!read.is_ok()) return read;
  if (bytes.empty()) return Status::error("%s: empty file", path.c_str());
  if (bytes.size() > static_cast<size_t>(INT_MAX))  // stb_image takes an int length
    return Status::error("%s: file too large (%zu bytes)", path.c_str(), bytes.size());
  if (looks_like_png(bytes)) return decode_png(bytes, path, out);
  if (looks_like_jpeg(bytes)) return decode_jpeg(bytes, path, out);
  if (looks_like_pnm(bytes.data(), bytes.size()))
    return decode_pnm_gray(bytes.data(), bytes.size(), path, out);
  return Status::error("%s: not a PNG, JPEG, PGM or PPM file (unrecognised first bytes)",
                       path.c_str());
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
  if (rgb == nullptr || w <= 0 || h <= 0)
    return Status::error("cannot write %s: invalid image %dx%d", path.c_str(), w, h);
  std::vector<uint8_t> png;
  auto append = [](void* context, void* data, int size) {
    auto* buffer = static_cast<std::vector<uint8_t>*>(context);
    buffer->insert(buffer->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
  };
  if (!stbi_write_png_to_func(append, &png, w, h, 3, rgb, w * 3))
    return Status::error("cannot write %s: PNG encoding failed", path.c_str());
  return write_file_atomically(path, png.data(), png.size());
}

}  // namespace xfeat::io
