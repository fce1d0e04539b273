#include "platform/io/png_decode.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <utility>
#include <vector>

namespace xfeat::io {
namespace {

// Ancillary chunks (iCCP, zTXt, iTXt...) larger than this, or more of them than this, are
// skipped with a libpng warning: real files carry a few kilobytes of them.
constexpr png_alloc_size_t kMaxChunkBytes = png_alloc_size_t{8} << 20;
constexpr png_uint_32 kMaxAncillaryChunks = 256;

// Everything the libpng callbacks and the setjmp frame share. Trivially destructible members only
// are touched between setjmp and longjmp, apart from the two vectors, which live in the caller's
// frame (a longjmp never skips their destructors).
struct PngRead {
  const uint8_t* data = nullptr;
  size_t size = 0;
  size_t at = 0;
  const ImageLimits* limits = nullptr;
  const std::string* name = nullptr;
  std::vector<uint8_t>* pixels = nullptr;
  std::vector<png_bytep>* rows = nullptr;
  png_uint_32 width = 0, height = 0;
  Status size_check;
  char error[160] = {};
};

void on_error(png_structp png, png_const_charp message) {
  auto* read = static_cast<PngRead*>(png_get_error_ptr(png));
  std::snprintf(read->error, sizeof read->error, "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}  // recoverable: the image is still decoded

void read_bytes(png_structp png, png_bytep out, png_size_t length) {
  auto* read = static_cast<PngRead*>(png_get_io_ptr(png));
  if (length > read->size - read->at) png_error(png, "truncated PNG data");
  std::memcpy(out, read->data + read->at, length);
  read->at += length;
}

// Returns false with read->error (or read->size_check) set on failure.
bool decode(png_structp png, png_infop info, PngRead* read) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, read, read_bytes);
  const png_uint_32 side = static_cast<png_uint_32>(kMaxImageSide);
  png_set_user_limits(png, side, side);
  png_set_chunk_malloc_max(png, kMaxChunkBytes);
  png_set_chunk_cache_max(png, kMaxAncillaryChunks);
  png_read_info(png, info);
  read->width = png_get_image_width(png, info);
  read->height = png_get_image_height(png, info);
  read->size_check = check_image_size(read->width, read->height, *read->limits, *read->name);
  if (!read->size_check) return false;

  // OpenCV's PngDecoder::readData for a grey 8-bit result, call for call.
  const int bit_depth = png_get_bit_depth(png, info);
  const int color_type = png_get_color_type(png, info);
  if (bit_depth > 8) png_set_strip_16(png);
  png_set_strip_alpha(png);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((color_type & PNG_COLOR_MASK_COLOR) == 0 && bit_depth < 8)
    png_set_expand_gray_1_2_4_to_8(png);
  png_set_rgb_to_gray(png, 1, 0.299, 0.587);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_channels(png, info) != 1 || png_get_bit_depth(png, info) != 8 ||
      png_get_rowbytes(png, info) != read->width)
    png_error(png, "unexpected layout after conversion to 8-bit grey");

  read->pixels->resize(static_cast<size_t>(read->width) * read->height);
  read->rows->resize(read->height);
  for (png_uint_32 y = 0; y < read->height; ++y)
    (*read->rows)[y] = read->pixels->data() + static_cast<size_t>(y) * read->width;
  png_read_image(png, read->rows->data());
  png_read_end(png, nullptr);
  return true;
}

}  // namespace

bool looks_like_png(const uint8_t* data, size_t size) {
  return size >= 8 && png_sig_cmp(data, 0, 8) == 0;
}

Status decode_png_gray(const uint8_t* data, size_t size, const std::string& name,
                       const ImageLimits& limits, image::GrayImage* out) {
  if (!looks_like_png(data, size))
    return Status::error("%s: cannot decode PNG: no PNG signature", name.c_str());
  std::vector<uint8_t> pixels;
  std::vector<png_bytep> rows;
  PngRead read;
  read.data = data;
  read.size = size;
  read.limits = &limits;
  read.name = &name;
  read.pixels = &pixels;
  read.rows = &rows;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &read, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return Status::error("%s: cannot decode PNG: out of memory", name.c_str());
  }
  const bool decoded = decode(png, info, &read);
  png_destroy_read_struct(&png, &info, nullptr);
  if (!read.size_check) return read.size_check;
  if (!decoded) return Status::error("%s: cannot decode PNG: %s", name.c_str(), read.error);
  out->width = static_cast<int>(read.width);
  out->height = static_cast<int>(read.height);
  out->pixels = std::move(pixels);
  return Status::ok();
}

}  // namespace xfeat::io
