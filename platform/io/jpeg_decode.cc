#include "platform/io/jpeg_decode.h"

// jpeglib.h needs FILE and size_t declared first.
#include <cstdio>
#include <jpeglib.h>
#include <jerror.h>

#include <csetjmp>
#include <cstring>
#include <utility>
#include <vector>

#include "platform/io/gray_conversion.h"

namespace xfeat::io {
namespace {

// libjpeg-turbo's own fuzzers use the same scan limit: a progressive file with thousands of tiny
// scans otherwise costs minutes of work for a few kilobytes.
constexpr int kMaxScans = 500;

// libjpeg's error manager extended with the jump back into decode() and the message. As in
// png_decode.cc, only trivially destructible state is live between setjmp and longjmp; the pixel
// vectors live in the caller's frame.
struct JpegRead {
  jpeg_error_mgr errors;
  jpeg_progress_mgr progress;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = {};
  const ImageLimits* limits;
  const std::string* name;
  std::vector<uint8_t>* pixels;
  std::vector<uint8_t>* cmyk_row;
  JDIMENSION width = 0, height = 0;
  Status size_check;
};

JpegRead* read_of(j_common_ptr cinfo) { return reinterpret_cast<JpegRead*>(cinfo->err); }

[[noreturn]] void fail(j_common_ptr cinfo, const char* message) {
  JpegRead* read = read_of(cinfo);
  std::snprintf(read->message, sizeof read->message, "%s", message);
  std::longjmp(read->jump, 1);
}

void on_error_exit(j_common_ptr cinfo) {
  char message[JMSG_LENGTH_MAX];
  (*cinfo->err->format_message)(cinfo, message);
  fail(cinfo, message);
}

// Warnings (level -1) are corrupt-data notes after which libjpeg goes on; data ending early would
// be filled with grey, so that one is an error here. Trace messages (level >= 0) are ignored.
void on_emit_message(j_common_ptr cinfo, int level) {
  if (level < 0 && cinfo->err->msg_code == JWRN_JPEG_EOF) fail(cinfo, "truncated JPEG data");
  if (level < 0) ++cinfo->err->num_warnings;
}

void on_progress(j_common_ptr cinfo) {
  const auto* d = reinterpret_cast<j_decompress_ptr>(cinfo);
  if (d->input_scan_number > kMaxScans) fail(cinfo, "more than 500 progressive scans");
}

bool decode(jpeg_decompress_struct* d, const uint8_t* data, size_t size, JpegRead* read) {
  if (setjmp(read->jump)) return false;
  jpeg_create_decompress(d);
  d->progress = &read->progress;
  // Working memory: progressive files hold every coefficient (2 bytes a sample, up to 4
  // components); nothing else comes close.
  d->mem->max_memory_to_use = static_cast<long>(read->limits->max_pixels) * 8 + (16L << 20);
  jpeg_mem_src(d, data, static_cast<unsigned long>(size));
  jpeg_read_header(d, TRUE);
  read->width = d->image_width;
  read->height = d->image_height;
  read->size_check = check_image_size(read->width, read->height, *read->limits, *read->name);
  if (!read->size_check) return false;

  const bool cmyk = d->num_components == 4;  // OpenCV's test for CMYK/YCCK
  d->out_color_space = cmyk ? JCS_CMYK : JCS_GRAYSCALE;
  jpeg_start_decompress(d);
  if (d->output_width != read->width || d->output_height != read->height ||
      d->output_components != (cmyk ? 4 : 1))
    fail(reinterpret_cast<j_common_ptr>(d), "unexpected output layout");
  read->pixels->resize(static_cast<size_t>(read->width) * read->height);
  if (cmyk) read->cmyk_row->resize(static_cast<size_t>(read->width) * 4);
  while (d->output_scanline < d->output_height) {
    uint8_t* gray = read->pixels->data() + static_cast<size_t>(d->output_scanline) * read->width;
    JSAMPROW row = cmyk ? read->cmyk_row->data() : gray;
    jpeg_read_scanlines(d, &row, 1);
    if (cmyk) {
      const uint8_t* p = read->cmyk_row->data();
      for (JDIMENSION x = 0; x < read->width; ++x, p += 4)
        gray[x] = cmyk_to_gray_opencv(p[0], p[1], p[2], p[3]);
    }
  }
  jpeg_finish_decompress(d);
  return true;
}

}  // namespace

bool looks_like_jpeg(const uint8_t* data, size_t size) {
  return size >= 3 && data[0] == 0xFF && data[1] == 0xD8 && data[2] == 0xFF;
}

Status decode_jpeg_gray(const uint8_t* data, size_t size, const std::string& name,
                        const ImageLimits& limits, image::GrayImage* out) {
  if (!looks_like_jpeg(data, size))
    return Status::error("%s: cannot decode JPEG: no JPEG start-of-image marker", name.c_str());
  std::vector<uint8_t> pixels, cmyk_row;
  JpegRead read;
  read.limits = &limits;
  read.name = &name;
  read.pixels = &pixels;
  read.cmyk_row = &cmyk_row;
  jpeg_decompress_struct d{};
  d.err = jpeg_std_error(&read.errors);
  read.errors.error_exit = on_error_exit;
  read.errors.emit_message = on_emit_message;
  read.progress.progress_monitor = on_progress;
  const bool decoded = decode(&d, data, size, &read);
  jpeg_destroy_decompress(&d);
  if (!read.size_check) return read.size_check;
  if (!decoded) return Status::error("%s: cannot decode JPEG: %s", name.c_str(), read.message);
  out->width = static_cast<int>(read.width);
  out->height = static_cast<int>(read.height);
  out->pixels = std::move(pixels);
  return Status::ok();
}

}  // namespace xfeat::io
