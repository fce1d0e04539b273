// cv::resize(src, dst, {dst_w, dst_h}, 0, 0, cv::INTER_AREA) for 8-bit grey images, reproduced so
// that frames resized here are the frames the PyTorch reference (which uses OpenCV) saw.
//
// OpenCV picks one of four methods from the size pair, and so does this file:
//   same size                     -> copy
//   shrink, integer factors       -> box average; 2x2: (sum + 2) >> 2, otherwise
//                                    round(sum * (1.f / area)) with round-half-to-even
//   shrink, other factors         -> exact fractional box coverage (each destination pixel averages
//                                    the source area it covers, partial pixels weighted by their
//                                    covered fraction), float weights and sums as in OpenCV's
//                                    resizeArea_, rounded half-to-even (cvRound)
//   enlarge along either axis     -> OpenCV's "area" bilinear: a destination pixel takes the single
//                                    source pixel it lies in, except across a source pixel
//                                    boundary, where it blends the two neighbours by the covered
//                                    fraction; 11-bit fixed-point weights and OpenCV's 8-bit
//                                    rounding. A shrinking axis of such a pair is treated the same
//                                    way, so it blends at most two source pixels (OpenCV does too)
// All four are bit-exact with OpenCV 4.x (checked against OpenCV 4.6 on a few hundred random size
// pairs, and on the 480x360 goldens).
#pragma once

#include <cstdint>
#include <vector>

#include "xfeat/gray_image.h"
#include "xfeat/status.h"

namespace xfeat::image {

// Builds the index/weight tables for one (source size, destination size) pair once; resize() then
// runs without allocating, so a camera loop can keep one AreaResizer per frame size.
class AreaResizer {
 public:
  AreaResizer(int src_w, int src_h, int dst_w, int dst_h);

  // Error if the sizes given to the constructor were not positive.
  const Status& status() const { return status_; }

  // src must be src_w x src_h; dst receives dst_h rows of dst_w bytes, dst_stride bytes apart.
  Status resize(GrayView src, uint8_t* dst, int dst_stride);

  int src_width() const { return src_w_; }
  int src_height() const { return src_h_; }
  int dst_width() const { return dst_w_; }
  int dst_height() const { return dst_h_; }

 private:
  enum class Method { kCopy, kBoxInteger, kBoxFractional, kAreaLinear };

  // One term of the fractional box: destination index `dst` gets weight * source[`src`].
  struct BoxTap {
    int src;
    int dst;
    float weight;
  };

  void build_box_fractional();
  void build_area_linear();
  void resize_box_integer(GrayView src, uint8_t* dst, int dst_stride) const;
  void resize_box_fractional(GrayView src, uint8_t* dst, int dst_stride);
  void resize_area_linear(GrayView src, uint8_t* dst, int dst_stride);

  int src_w_, src_h_, dst_w_, dst_h_;
  Status status_;
  Method method_ = Method::kCopy;

  // kBoxInteger
  int factor_x_ = 1, factor_y_ = 1;

  // kBoxFractional: taps sorted by destination; y_first_[dy]..y_first_[dy+1] are row dy's taps.
  std::vector<BoxTap> x_taps_, y_taps_;
  std::vector<int> y_first_;
  std::vector<float> row_sum_, weighted_row_;  // dst_w each: scratch reused by every call

  // kAreaLinear: left source column and the two 11-bit weights per destination column/row;
  // columns from x_blend_end_ on take one source pixel (OpenCV's xmax).
  std::vector<int> x_src_, y_src_;
  std::vector<int16_t> x_weight_, y_weight_;  // 2 per entry
  int x_blend_end_ = 0;
  std::vector<int32_t> h_rows_[2];  // horizontally resized source rows, dst_w each
  int h_row_src_[2] = {-1, -1};     // which source row each h_rows_ holds
};

// One-shot convenience: builds an AreaResizer (allocates) and runs it. Per-frame code should keep
// an AreaResizer instead.
Status resize_area_u8(GrayView src, uint8_t* dst, int dst_w, int dst_h, int dst_stride);

}  // namespace xfeat::image
