// Grey frames to baseline JPEG with libjpeg-turbo, into a buffer reserved once. Runs on the view
// server's thread, never on the tracking thread.
//
// Allocation: libjpeg keeps its compressor (the permanent pool) from construction to destruction,
// but allocates and frees its per-image pools (a few tens of kB of tables and row buffers) inside
// every encode(): libjpeg's memory manager has no way to reuse them. That is one malloc'd set per
// view frame on the view thread, at the view rate (ViewOptions::fps), and none on the tracking thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "xfeat/gray_image.h"
#include "xfeat/status.h"

namespace xfeat::view {

class JpegEncoder {
 public:
  // Room for frames up to max_width x max_height at any quality.
  JpegEncoder(int max_width, int max_height, int quality);
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  // Encodes `frame` (at most the size given at construction); data()/size() hold the JPEG until
  // the next call.
  Status encode(const image::GrayView& frame);
  const uint8_t* data() const { return buffer_.get(); }
  size_t size() const { return size_; }
  size_t capacity() const { return capacity_; }

 private:
  struct Codec;  // libjpeg's structures, kept out of this header
  std::unique_ptr<Codec> codec_;
  std::unique_ptr<uint8_t[]> buffer_;
  size_t capacity_ = 0;
  size_t size_ = 0;
  int max_width_ = 0, max_height_ = 0, quality_ = 0;
};

}  // namespace xfeat::view
