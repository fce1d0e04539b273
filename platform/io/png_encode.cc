#include "platform/io/png_encode.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>

namespace xfeat::io {
namespace {

struct PngWrite {
  std::vector<uint8_t>* png;
  char error[160] = {};
};

void on_error(png_structp png, png_const_charp message) {
  auto* write = static_cast<PngWrite*>(png_get_error_ptr(png));
  std::snprintf(write->error, sizeof write->error, "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* write = static_cast<PngWrite*>(png_get_io_ptr(png));
  write->png->insert(write->png->end(), data, data + length);
}

void flush(png_structp) {}

// Only trivially destructible locals between setjmp and a longjmp (see png_decode.cc).
bool encode(png_structp png, png_infop info, const uint8_t* samples, int width, int height,
            int channels, PngWrite* write) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, write, append_bytes, flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const size_t row_bytes = static_cast<size_t>(width) * channels;
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(samples + row_bytes * static_cast<size_t>(y)));
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

Status encode_png(const uint8_t* samples, int width, int height, int channels,
                  const std::string& name, std::vector<uint8_t>* png) {
  if (samples == nullptr || width <= 0 || height <= 0 || (channels != 1 && channels != 3))
    return Status::error("cannot write %s: invalid image %dx%d with %d channels", name.c_str(),
                         width, height, channels);
  png->clear();
  PngWrite write{png};
  png_structp writer = png_create_write_struct(PNG_LIBPNG_VER_STRING, &write, on_error, on_warning);
  png_infop info = writer ? png_create_info_struct(writer) : nullptr;
  if (info == nullptr) {
    png_destroy_write_struct(&writer, nullptr);
    return Status::error("cannot write %s: out of memory", name.c_str());
  }
  const bool encoded = encode(writer, info, samples, width, height, channels, &write);
  png_destroy_write_struct(&writer, &info);
  if (!encoded) return Status::error("cannot write %s: PNG encoding failed: %s", name.c_str(), write.error);
  return Status::ok();
}

}  // namespace xfeat::io
