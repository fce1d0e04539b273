// An image file made into a frame of the graph's size: read as grey, area-resized when its size
// differs, with the factors that map frame pixels back to the file's pixels.
#pragma once

#include <string>

#include "xfeat/gray_image.h"
#include "xfeat/status.h"

namespace xfeat::cli {

struct ImageFrame {
  image::GrayImage frame;             // frame_w x frame_h
  int source_w = 0, source_h = 0;
  float to_source_x = 1.0f, to_source_y = 1.0f;  // source pixels per frame pixel
};

Status load_image_frame(const std::string& path, int frame_w, int frame_h, ImageFrame* out);

}  // namespace xfeat::cli
