#include "runtime/track/image_pyramid.h"

#include <algorithm>
#include <cstddef>

#include "runtime/kernels/generic/kernels.h"
#include "runtime/threads/thread_pool.h"
#if defined(__aarch64__)
#include "runtime/kernels/arm/kernels_neon.h"
#endif

namespace xfeat {
namespace {

// The gradient kernel of this build (the aarch64 build compiles the NEON kernels,
// runtime/kernels/CMakeLists.txt).
#if defined(__aarch64__)
constexpr auto scharr_gradients = &kernels::f32_scharr_gradients__neon_x8;
#else
constexpr auto scharr_gradients = &kernels::f32_scharr_gradients__generic;
#endif

}  // namespace

ImagePyramid::ImagePyramid(int max_width, int max_height, int levels, int pad)
    : max_width_(std::max(max_width, 1)),
      max_height_(std::max(max_height, 1)),
      levels_(std::clamp(levels, 1, kMaxLevels)),
      pad_(std::max(pad, 2)) {  // the pyramid step reads 2 pixels beyond the edges
  size_t total = 0;
  int w = max_width_, h = max_height_;
  for (int l = 0; l < levels_; ++l) {
    offsets_[l] = total;
    total += static_cast<size_t>(w + 2 * pad_) * (h + 2 * pad_);
    w = (w + 1) / 2, h = (h + 1) / 2;
  }
  storage_.assign(total, 0.0f);
  gx_.assign(total, 0.0f);
  gy_.assign(total, 0.0f);
}

void ImagePyramid::replicate_border(int l) {
  const kernels::LkPlane& p = planes_[l];
  float* origin = storage_.data() + offsets_[l] + static_cast<size_t>(pad_) * p.stride + pad_;
  for (int y = 0; y < p.height; ++y) {
    float* row = origin + static_cast<ptrdiff_t>(y) * p.stride;
    std::fill(row - pad_, row, row[0]);
    std::fill(row + p.width, row + p.width + pad_, row[p.width - 1]);
  }
  const size_t row_floats = static_cast<size_t>(p.stride);
  float* first = origin - pad_;
  float* last = first + static_cast<ptrdiff_t>(p.height - 1) * p.stride;
  for (int k = 1; k <= pad_; ++k) {
    std::copy_n(first, row_floats, first - static_cast<ptrdiff_t>(k) * p.stride);
    std::copy_n(last, row_floats, last + static_cast<ptrdiff_t>(k) * p.stride);
  }
}

Status ImagePyramid::build(const image::GrayView& frame, ThreadPool* pool) {
  if (frame.data == nullptr || frame.width <= 0 || frame.height <= 0 || frame.stride_bytes < frame.width) {
    return Status::error("ImagePyramid: empty frame (%dx%d)", frame.width, frame.height);
  }
  if (frame.width > max_width_ || frame.height > max_height_) {
    return Status::error("ImagePyramid: frame %dx%d is larger than the planned %dx%d", frame.width, frame.height,
                         max_width_, max_height_);
  }
  // Every row of a level, and of its gradients, is computed alone: split over the pool by rows.
  constexpr int kRowGrain = 8;
  int w = frame.width, h = frame.height;
  for (int l = 0; l < levels_; ++l) {
    kernels::LkPlane& p = planes_[l];
    p.width = w, p.height = h, p.stride = w + 2 * pad_, p.pad = pad_;
    p.data = storage_.data() + offsets_[l] + static_cast<size_t>(pad_) * p.stride + pad_;
    float* origin = const_cast<float*>(p.data);
    if (l == 0) {
      parallel_for_or_inline(pool, h, kRowGrain, [&](int begin, int end) {
        for (int y = begin; y < end; ++y)
          // Grey levels as floats, undivided: a plain conversion (the extractor's u8_to_f32 kernel
          // divides, which at a divisor of 1 gives the same values at 4x the estimated A53 cycles).
          std::copy_n(frame.row(y), w, origin + static_cast<ptrdiff_t>(y) * p.stride);
      });
    } else {
      const kernels::LkPlane& above = planes_[l - 1];
      // Output rows [begin, end) read input rows 2 begin - 2 .. 2 end (the padding covers the edges).
      parallel_for_or_inline(pool, h, kRowGrain, [&](int begin, int end) {
        kernels::f32_pyramid_down2__generic(2 * (end - begin), above.width,
                                            above.data + static_cast<ptrdiff_t>(2 * begin) * above.stride, above.stride,
                                            origin + static_cast<ptrdiff_t>(begin) * p.stride, p.stride);
      });
    }
    replicate_border(l);
    // The gradients of the padded plane but its outermost ring (they read one pixel around).
    const ptrdiff_t first = -static_cast<ptrdiff_t>(pad_ - 1) * (p.stride + 1);
    const size_t at = static_cast<size_t>(p.data - storage_.data());
    p.gx = gx_.data() + at, p.gy = gy_.data() + at;
    parallel_for_or_inline(pool, h + 2 * (pad_ - 1), kRowGrain, [&](int begin, int end) {
      const ptrdiff_t o = first + static_cast<ptrdiff_t>(begin) * p.stride;
      scharr_gradients(end - begin, w + 2 * (pad_ - 1), p.data + o, p.stride, const_cast<float*>(p.gx) + o,
                       const_cast<float*>(p.gy) + o);
    });
    w = (w + 1) / 2, h = (h + 1) / 2;
  }
  return Status::ok();
}

}  // namespace xfeat
