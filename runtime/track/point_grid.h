// Points bucketed by a square grid of cells (a counting sort), for radius queries without
// visiting every point: guided matching finds the keypoints near a track's prediction, and new
// tracks keep their distance from live ones. Storage is planned at construction; build() and
// queries never allocate.
//
//   PointGrid grid(4096, 480, 360, /*cell*/ 8.0f);
//   grid.build(xy, xy + 1, /*stride*/ 2, n);
//   grid.for_each_near(x, y, 4.0f, [&](int i) { ... });  // every point within 4 px, maybe more
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace xfeat {

class PointGrid {
 public:
  PointGrid(int max_points, int max_width, int max_height, float cell)
      : cell_(std::max(cell, 1.0f)),
        cols_(static_cast<int>(std::ceil(std::max(max_width, 1) / cell_))),
        rows_(static_cast<int>(std::ceil(std::max(max_height, 1) / cell_))),
        start_(static_cast<size_t>(cols_) * rows_ + 1),
        items_(std::max(max_points, 0)),
        cell_of_(std::max(max_points, 0)) {}

  int capacity() const { return static_cast<int>(items_.size()); }

  // Buckets points i < n at (x[i * stride], y[i * stride]); n <= capacity(). Points off the grid
  // go to its edge cells (queries still compare distances).
  void build(const float* x, const float* y, int stride, int n) {
    std::fill(start_.begin(), start_.end(), 0);
    for (int i = 0; i < n; ++i) {
      cell_of_[i] = cell_index(x[static_cast<size_t>(i) * stride], y[static_cast<size_t>(i) * stride]);
      ++start_[cell_of_[i] + 1];
    }
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    // Fill each cell in ascending point order (stable), so queries visit points deterministically.
    for (int i = 0; i < n; ++i) items_[start_[cell_of_[i]]++] = i;
    for (size_t c = start_.size() - 1; c > 0; --c) start_[c] = start_[c - 1];
    start_[0] = 0;
  }

  // Calls f(i) for every point in the cells that overlap the square of half-side `radius` about
  // (x, y): a superset of the points within `radius`; the caller checks the distance.
  template <class F>
  void for_each_near(float x, float y, float radius, F&& f) const {
    const int c0 = column(x - radius), c1 = column(x + radius);
    const int r0 = row(y - radius), r1 = row(y + radius);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        const int cell = r * cols_ + c;
        for (int k = start_[cell]; k < start_[cell + 1]; ++k) f(items_[k]);
      }
  }

 private:
  int column(float x) const { return clamp_index(x, cols_); }
  int row(float y) const { return clamp_index(y, rows_); }
  int clamp_index(float v, int count) const {
    const float c = v / cell_;  // NaN and far-off values land on an edge cell
    if (!(c >= 0.0f)) return 0;
    return c >= static_cast<float>(count) ? count - 1 : static_cast<int>(c);
  }
  int cell_index(float x, float y) const { return row(y) * cols_ + column(x); }

  float cell_;
  int cols_, rows_;
  std::vector<int> start_;    // [cells + 1] first item of each cell
  std::vector<int> items_;    // [max_points] point indices, cell by cell
  std::vector<int> cell_of_;  // [max_points] build scratch
};

}  // namespace xfeat
