#include "platform/view/jpeg_encoder.h"

#include <csetjmp>
#include <cstdio>

#include <jpeglib.h>  // after <cstdio>: it uses FILE without including it

namespace xfeat::view {
namespace {

// Worst case of a baseline grey JPEG: libjpeg-turbo's tjBufSize() bound for one component (an
// 8x8 block never takes more than 4x its pixel count after Huffman coding) plus the headers.
size_t jpeg_bound(int width, int height) {
  constexpr size_t kHeadersBytes = 2048;
  const size_t w = (static_cast<size_t>(width) + 7) & ~size_t{7};
  const size_t h = (static_cast<size_t>(height) + 7) & ~size_t{7};
  return w * h * 4 + kHeadersBytes;
}

}  // namespace

struct JpegEncoder::Codec {
  jpeg_compress_struct cinfo;
  struct Errors {
    jpeg_error_mgr mgr;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
  } errors;
  jpeg_destination_mgr destination;
  bool overflow = false;

  // libjpeg's default error_exit() calls exit(): jump back into encode() instead.
  static void error_exit(j_common_ptr c) {
    Errors* e = reinterpret_cast<Errors*>(c->err);
    (*c->err->format_message)(c, e->message);
    std::longjmp(e->jump, 1);
  }
  static void output_message(j_common_ptr) {}  // warnings: none are possible when encoding
  static void init_destination(j_compress_ptr) {}
  // Called only when the buffer is full, which jpeg_bound() rules out: refuse the frame.
  static boolean empty_output_buffer(j_compress_ptr c) {
    Codec* self = static_cast<Codec*>(c->client_data);
    self->overflow = true;
    (*c->err->error_exit)(reinterpret_cast<j_common_ptr>(c));
    return FALSE;
  }
  static void term_destination(j_compress_ptr) {}
};

JpegEncoder::JpegEncoder(int max_width, int max_height, int quality)
    : codec_(new Codec()), max_width_(max_width), max_height_(max_height), quality_(quality) {
  capacity_ = jpeg_bound(max_width, max_height);
  buffer_.reset(new uint8_t[capacity_]);
  Codec& c = *codec_;
  c.cinfo.err = jpeg_std_error(&c.errors.mgr);
  c.errors.mgr.error_exit = Codec::error_exit;
  c.errors.mgr.output_message = Codec::output_message;
  jpeg_create_compress(&c.cinfo);
  c.cinfo.client_data = &c;
  c.destination.init_destination = Codec::init_destination;
  c.destination.empty_output_buffer = Codec::empty_output_buffer;
  c.destination.term_destination = Codec::term_destination;
  c.cinfo.dest = &c.destination;
}

JpegEncoder::~JpegEncoder() { jpeg_destroy_compress(&codec_->cinfo); }

Status JpegEncoder::encode(const image::GrayView& frame) {
  size_ = 0;
  if (frame.width < 1 || frame.height < 1 || frame.width > max_width_ || frame.height > max_height_)
    return Status::error("view: a %dx%d frame does not fit the %dx%d JPEG encoder", frame.width, frame.height,
                         max_width_, max_height_);
  Codec& c = *codec_;
  c.overflow = false;
  c.destination.next_output_byte = buffer_.get();
  c.destination.free_in_buffer = capacity_;
  if (setjmp(c.errors.jump)) {  // from error_exit(): nothing here needs unwinding but libjpeg's state
    jpeg_abort_compress(&c.cinfo);
    return Status::error("view: JPEG encoding failed: %s", c.overflow ? "output buffer full" : c.errors.message);
  }
  c.cinfo.image_width = static_cast<JDIMENSION>(frame.width);
  c.cinfo.image_height = static_cast<JDIMENSION>(frame.height);
  c.cinfo.input_components = 1;
  c.cinfo.in_color_space = JCS_GRAYSCALE;
  jpeg_set_defaults(&c.cinfo);
  jpeg_set_quality(&c.cinfo, quality_, TRUE);
  c.cinfo.dct_method = JDCT_ISLOW;
  jpeg_start_compress(&c.cinfo, TRUE);
  while (c.cinfo.next_scanline < c.cinfo.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(frame.row(static_cast<int>(c.cinfo.next_scanline)));
    jpeg_write_scanlines(&c.cinfo, &row, 1);
  }
  jpeg_finish_compress(&c.cinfo);
  size_ = capacity_ - c.destination.free_in_buffer;
  return Status::ok();
}

}  // namespace xfeat::view
