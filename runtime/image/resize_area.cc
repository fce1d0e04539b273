// Port of OpenCV's INTER_AREA decision and arithmetic (imgproc/src/resize.cpp, 4.x) for one 8-bit
// channel. The order of float operations matters for bit-exactness, so loops follow OpenCV's; this
// library is built with -ffp-contract=off so no compiler fuses them into FMAs on ARM.
#include "runtime/image/resize_area.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>

namespace xfeat::image {
namespace {

// OpenCV's INTER_RESIZE_COEF_BITS: bilinear weights are 11-bit fixed point.
constexpr int kCoefBits = 11;
constexpr int kCoefScale = 1 << kCoefBits;

// cvRound: round half to even (the FPU default), as saturate_cast<> does.
inline int round_half_even(double v) { return static_cast<int>(std::lrint(v)); }
inline int round_half_even(float v) { return static_cast<int>(std::lrint(v)); }

inline int floor_to_int(double v) { return static_cast<int>(std::floor(v)); }
inline int ceil_to_int(double v) { return static_cast<int>(std::ceil(v)); }

inline uint8_t saturate_u8(int v) { return static_cast<uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v)); }
inline int16_t saturate_i16(int v) {
  return static_cast<int16_t>(v < INT16_MIN ? INT16_MIN : (v > INT16_MAX ? INT16_MAX : v));
}

// computeResizeAreaTab: for each destination cell [d*scale, (d+1)*scale) one tap per source pixel
// it touches, weighted by covered length / cell width. Slivers under 1e-3 pixel are dropped.
void build_box_taps(int src_size, int dst_size, double scale, std::vector<int>* first,
                    std::vector<float>* weights, std::vector<int>* sources) {
  for (int d = 0; d < dst_size; ++d) {
    const double fs1 = d * scale;
    const double fs2 = fs1 + scale;
    const double cell_width = std::min(scale, src_size - fs1);
    int s1 = ceil_to_int(fs1);
    int s2 = floor_to_int(fs2);
    s2 = std::min(s2, src_size - 1);
    s1 = std::min(s1, s2);
    first->push_back(static_cast<int>(sources->size()));
    if (s1 - fs1 > 1e-3) {
      sources->push_back(s1 - 1);
      weights->push_back(static_cast<float>((s1 - fs1) / cell_width));
    }
    for (int s = s1; s < s2; ++s) {
      sources->push_back(s);
      weights->push_back(static_cast<float>(1.0 / cell_width));
    }
    if (fs2 - s2 > 1e-3) {
      sources->push_back(s2);
      weights->push_back(
          static_cast<float>(std::min(std::min(fs2 - s2, 1.0), cell_width) / cell_width));
    }
  }
  first->push_back(static_cast<int>(sources->size()));
}

}  // namespace

AreaResizer::AreaResizer(int src_w, int src_h, int dst_w, int dst_h)
    : src_w_(src_w), src_h_(src_h), dst_w_(dst_w), dst_h_(dst_h) {
  if (src_w <= 0 || src_h <= 0 || dst_w <= 0 || dst_h <= 0) {
    status_ = Status::error("resize_area: sizes must be positive, got %dx%d -> %dx%d", src_w, src_h,
                            dst_w, dst_h);
    return;
  }
  if (src_w == dst_w && src_h == dst_h) {
    method_ = Method::kCopy;
    return;
  }
  // OpenCV derives the scale from the inverse ratio; 1/(d/s) can differ from s/d in the last bit,
  // which decides the integer-factor test and the table weights.
  const double inv_scale_x = static_cast<double>(dst_w) / src_w;
  const double inv_scale_y = static_cast<double>(dst_h) / src_h;
  const double scale_x = 1.0 / inv_scale_x;
  const double scale_y = 1.0 / inv_scale_y;
  if (scale_x >= 1 && scale_y >= 1) {
    const int iscale_x = round_half_even(scale_x);
    const int iscale_y = round_half_even(scale_y);
    if (std::abs(scale_x - iscale_x) < DBL_EPSILON && std::abs(scale_y - iscale_y) < DBL_EPSILON) {
      method_ = Method::kBoxInteger;
      factor_x_ = iscale_x;
      factor_y_ = iscale_y;
    } else {
      method_ = Method::kBoxFractional;
      build_box_fractional();
    }
  } else {
    method_ = Method::kAreaLinear;
    build_area_linear();
  }
}

void AreaResizer::build_box_fractional() {
  const double scale_x = 1.0 / (static_cast<double>(dst_w_) / src_w_);
  const double scale_y = 1.0 / (static_cast<double>(dst_h_) / src_h_);
  std::vector<int> first, sources;
  std::vector<float> weights;

  build_box_taps(src_w_, dst_w_, scale_x, &first, &weights, &sources);
  x_taps_.clear();
  for (int d = 0; d < dst_w_; ++d)
    for (int k = first[d]; k < first[d + 1]; ++k) x_taps_.push_back({sources[k], d, weights[k]});

  first.clear();
  sources.clear();
  weights.clear();
  build_box_taps(src_h_, dst_h_, scale_y, &first, &weights, &sources);
  y_taps_.clear();
  for (int d = 0; d < dst_h_; ++d)
    for (int k = first[d]; k < first[d + 1]; ++k) y_taps_.push_back({sources[k], d, weights[k]});
  y_first_ = first;

  row_sum_.assign(dst_w_, 0.f);
  weighted_row_.assign(dst_w_, 0.f);
}

void AreaResizer::build_area_linear() {
  const double inv_scale_x = static_cast<double>(dst_w_) / src_w_;
  const double inv_scale_y = static_cast<double>(dst_h_) / src_h_;
  const double scale_x = 1.0 / inv_scale_x;
  const double scale_y = 1.0 / inv_scale_y;

  // fx: how far into the next source pixel the destination pixel reaches, 0 when it lies inside
  // one.
  x_src_.resize(dst_w_);
  x_weight_.resize(2 * dst_w_);
  x_blend_end_ = dst_w_;
  for (int dx = 0; dx < dst_w_; ++dx) {
    int sx = floor_to_int(dx * scale_x);
    float fx = static_cast<float>((dx + 1) - (sx + 1) * inv_scale_x);
    fx = fx <= 0 ? 0.f : fx - static_cast<float>(floor_to_int(fx));
    if (sx < 0) fx = 0, sx = 0;
    if (sx + 1 >= src_w_) {
      x_blend_end_ = std::min(x_blend_end_, dx);
      if (sx >= src_w_ - 1) fx = 0, sx = src_w_ - 1;
    }
    x_src_[dx] = sx;
    x_weight_[2 * dx] = saturate_i16(round_half_even((1.f - fx) * kCoefScale));
    x_weight_[2 * dx + 1] = saturate_i16(round_half_even(fx * kCoefScale));
  }

  // Rows are not clamped here: the second row index is clamped when read, as in OpenCV.
  y_src_.resize(dst_h_);
  y_weight_.resize(2 * dst_h_);
  for (int dy = 0; dy < dst_h_; ++dy) {
    const int sy = floor_to_int(dy * scale_y);
    float fy = static_cast<float>((dy + 1) - (sy + 1) * inv_scale_y);
    fy = fy <= 0 ? 0.f : fy - static_cast<float>(floor_to_int(fy));
    y_src_[dy] = sy;
    y_weight_[2 * dy] = saturate_i16(round_half_even((1.f - fy) * kCoefScale));
    y_weight_[2 * dy + 1] = saturate_i16(round_half_even(fy * kCoefScale));
  }

  for (auto& row : h_rows_) row.assign(dst_w_, 0);
  h_row_src_[0] = h_row_src_[1] = -1;
}

Status AreaResizer::resize(GrayView src, uint8_t* dst, int dst_stride) {
  if (!status_.is_ok()) return status_;
  if (src.data == nullptr || dst == nullptr) return Status::error("resize_area: null image buffer");
  if (src.width != src_w_ || src.height != src_h_)
    return Status::error("resize_area: source is %dx%d, resizer was built for %dx%d", src.width,
                         src.height, src_w_, src_h_);
  if (src.stride_bytes < src.width || dst_stride < dst_w_)
    return Status::error("resize_area: stride shorter than a row (src %d < %d or dst %d < %d)",
                         src.stride_bytes, src.width, dst_stride, dst_w_);
  switch (method_) {
    case Method::kCopy:
      for (int y = 0; y < dst_h_; ++y)
        std::memcpy(dst + static_cast<long>(y) * dst_stride, src.row(y), dst_w_);
      break;
    case Method::kBoxInteger:
      resize_box_integer(src, dst, dst_stride);
      break;
    case Method::kBoxFractional:
      resize_box_fractional(src, dst, dst_stride);
      break;
    case Method::kAreaLinear:
      resize_area_linear(src, dst, dst_stride);
      break;
  }
  return Status::ok();
}

// resizeAreaFast_: the 2x2 case has its own integer rounding in OpenCV; other factors multiply
// by a float reciprocal and round half to even.
void AreaResizer::resize_box_integer(GrayView src, uint8_t* dst, int dst_stride) const {
  const int area = factor_x_ * factor_y_;
  const float inv_area = 1.f / area;
  const bool two_by_two = factor_x_ == 2 && factor_y_ == 2;
  for (int dy = 0; dy < dst_h_; ++dy) {
    uint8_t* out = dst + static_cast<long>(dy) * dst_stride;
    for (int dx = 0; dx < dst_w_; ++dx) {
      int sum = 0;
      for (int ky = 0; ky < factor_y_; ++ky) {
        const uint8_t* in = src.row(dy * factor_y_ + ky) + dx * factor_x_;
        for (int kx = 0; kx < factor_x_; ++kx) sum += in[kx];
      }
      out[dx] = two_by_two ? static_cast<uint8_t>((sum + 2) >> 2)
                           : saturate_u8(round_half_even(static_cast<float>(sum) * inv_area));
    }
  }
}

// ResizeArea_Invoker: each source row is box-filtered horizontally into weighted_row_, then added
// to the destination row with its vertical weight. A source row shared by two destination rows is
// filtered once (OpenCV filters it twice; the values are identical).
void AreaResizer::resize_box_fractional(GrayView src, uint8_t* dst, int dst_stride) {
  int filtered_row = -1;
  for (int dy = 0; dy < dst_h_; ++dy) {
    for (int j = y_first_[dy]; j < y_first_[dy + 1]; ++j) {
      const BoxTap& tap_y = y_taps_[j];
      if (tap_y.src != filtered_row) {
        const uint8_t* in = src.row(tap_y.src);
        std::fill(weighted_row_.begin(), weighted_row_.end(), 0.f);
        for (const BoxTap& tap_x : x_taps_)
          weighted_row_[tap_x.dst] += in[tap_x.src] * tap_x.weight;
        filtered_row = tap_y.src;
      }
      const float beta = tap_y.weight;
      if (j == y_first_[dy]) {
        for (int dx = 0; dx < dst_w_; ++dx) row_sum_[dx] = beta * weighted_row_[dx];
      } else {
        for (int dx = 0; dx < dst_w_; ++dx) row_sum_[dx] += beta * weighted_row_[dx];
      }
    }
    uint8_t* out = dst + static_cast<long>(dy) * dst_stride;
    for (int dx = 0; dx < dst_w_; ++dx) out[dx] = saturate_u8(round_half_even(row_sum_[dx]));
  }
}

// resizeGeneric_ with HResizeLinear / VResizeLinear: horizontal pass to 11-bit fixed point, then
// OpenCV's 8-bit vertical rule, which drops 4 bits before each 16-bit multiply-high and rounds the
// remaining 2 bits half up (the same formula in its SIMD body and its scalar tail).
void AreaResizer::resize_area_linear(GrayView src, uint8_t* dst, int dst_stride) {
  auto filtered = [&](int sy, int keep_slot) -> int {
    for (int s = 0; s < 2; ++s)
      if (h_row_src_[s] == sy) return s;
    const int slot = keep_slot == 0 ? 1 : 0;
    const uint8_t* in = src.row(sy);
    int32_t* out = h_rows_[slot].data();
    int dx = 0;
    for (; dx < x_blend_end_; ++dx) {
      const int sx = x_src_[dx];
      out[dx] = in[sx] * x_weight_[2 * dx] + in[sx + 1] * x_weight_[2 * dx + 1];
    }
    for (; dx < dst_w_; ++dx) out[dx] = in[x_src_[dx]] * kCoefScale;
    h_row_src_[slot] = sy;
    return slot;
  };

  // Cached rows belong to the previous call's image.
  h_row_src_[0] = h_row_src_[1] = -1;
  for (int dy = 0; dy < dst_h_; ++dy) {
    const int sy0 = std::clamp(y_src_[dy], 0, src_h_ - 1);
    const int sy1 = std::clamp(y_src_[dy] + 1, 0, src_h_ - 1);
    const int slot0 = filtered(sy0, -1);
    const int slot1 = filtered(sy1, slot0);
    const int32_t* row0 = h_rows_[slot0].data();
    const int32_t* row1 = h_rows_[slot1].data();
    const int b0 = y_weight_[2 * dy];
    const int b1 = y_weight_[2 * dy + 1];
    uint8_t* out = dst + static_cast<long>(dy) * dst_stride;
    for (int dx = 0; dx < dst_w_; ++dx)
      out[dx] = saturate_u8((((row0[dx] >> 4) * b0 >> 16) + ((row1[dx] >> 4) * b1 >> 16) + 2) >> 2);
  }
}

Status resize_area_u8(GrayView src, uint8_t* dst, int dst_w, int dst_h, int dst_stride) {
  AreaResizer resizer(src.width, src.height, dst_w, dst_h);
  return resizer.resize(src, dst, dst_stride);
}

}  // namespace xfeat::image
