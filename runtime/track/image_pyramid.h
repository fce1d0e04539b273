// The image pyramid Lucas–Kanade tracks on: level 0 is the grey frame (as floats, grey levels
// 0..255), each next level the previous one smoothed and halved (kernels::f32_pyramid_down2). Every
// level is padded by replicating its border, so a window near or past an edge reads the edge's
// pixels instead of memory outside. Each level also keeps its Scharr gradients
// (kernels::f32_scharr_gradients), which every Lucas–Kanade template on it samples. Storage for the
// largest frame is allocated by the constructor; build() never allocates and takes any frame up to
// that size.
//
//   ImagePyramid pyramid(480, 360, /*levels*/ 4, /*pad*/ kernels::lk_required_pad(10));
//   pyramid.build(frame);  const kernels::LkPlane& fine = pyramid.level(0);
#pragma once

#include <vector>

#include "xfeat/gray_image.h"
#include "runtime/kernels/lk_refine.h"
#include "xfeat/status.h"

namespace xfeat {

class ThreadPool;  // runtime/threads/thread_pool.h

class ImagePyramid {
 public:
  static constexpr int kMaxLevels = 8;

  ImagePyramid(int max_width, int max_height, int levels, int pad);

  // Levels of `frame` (1 x 1 at least: a small frame's coarse levels stop halving). An error for a
  // frame larger than the constructor's, or empty. `pool`: each level and its gradients are split
  // over its threads by rows (the same planes at every thread count); nullptr: the calling thread.
  Status build(const image::GrayView& frame, ThreadPool* pool = nullptr);

  int levels() const { return levels_; }
  int width() const { return planes_[0].width; }
  int height() const { return planes_[0].height; }
  const kernels::LkPlane& level(int l) const { return planes_[l]; }
  size_t bytes() const { return 3 * storage_.size() * sizeof(float); }

 private:
  void replicate_border(int l);

  int max_width_, max_height_, levels_, pad_;
  std::vector<float> storage_, gx_, gy_;  // the levels, and their gradients laid out alike
  size_t offsets_[kMaxLevels] = {};  // where each level's padded plane starts in storage_
  kernels::LkPlane planes_[kMaxLevels];
};

}  // namespace xfeat
