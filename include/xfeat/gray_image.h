// 8-bit single-channel images: the frame format between image files, cameras and the network.
// GrayImage owns tightly packed pixels (stride = width); GrayView borrows any strided buffer, so a
// camera frame or a crop can be processed without a copy.
#pragma once

#include <cstdint>
#include <vector>

namespace xfeat::image {

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // row-major, width * height bytes, stride = width
};

// Non-owning. Rows are stride_bytes apart (>= width); the buffer must outlive the view.
struct GrayView {
  const uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  int stride_bytes = 0;

  const uint8_t* row(int y) const { return data + static_cast<long>(y) * stride_bytes; }
};

inline GrayView view_of(const GrayImage& img) {
  return GrayView{img.pixels.data(), img.width, img.height, img.width};
}

}  // namespace xfeat::image
