// `images:DIR`: the image files of a directory (png, pgm, ppm, jpg, jpeg; any letter case), in
// sorted name order, each read as grey (io::read_gray_image, OpenCV's rules) and fitted to the
// graph size. Replays recorded sequences such as TUM RGB-D through the live pipeline.
//
// Timestamps: a file named like a decimal number of seconds with a fractional part (TUM:
// 1311868169.163498.png) gives t_capture_us = that time; other names (including bare integers,
// which are usually frame indices such as 000123.png) get the monotonic time the file was read.
// Decoding allocates per frame; this source is for replay, not for the allocation-free loop.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "platform/capture/frame_converter.h"
#include "xfeat/frame_fit.h"
#include "xfeat/frame_source.h"

namespace xfeat::capture {

class ImageDirectorySource final : public FrameSource {
 public:
  ImageDirectorySource(std::string directory, int frame_w, int frame_h, FitMode fit);

  Status start() override;
  Status next(CapturedFrame* out, int timeout_ms) override;
  void stop() override;
  const char* describe() const override { return description_.c_str(); }
  int frame_width() const override { return frame_w_; }
  int frame_height() const override { return frame_h_; }

  // Files found by start(), full paths in the order they are delivered.
  const std::vector<std::string>& files() const { return files_; }

 private:
  const std::string directory_;
  const std::string name_;  // "images:DIR"
  const int frame_w_, frame_h_;
  const FitMode fit_;
  std::vector<std::string> files_;
  size_t next_index_ = 0;
  bool started_ = false;
  image::GrayImage decoded_;
  image::GrayImage frame_;
  FrameConverter converter_;
  std::string description_;
};

// Seconds in a TUM-style file name ("1311868169.163498.png") as microseconds; false when the name
// (without its extension) is not digits '.' digits.
bool timestamp_from_file_name(const std::string& file_name, int64_t* t_us);

}  // namespace xfeat::capture
