#include "pipeline/source_pixels.h"

#include <Eigen/Core>
#include <Eigen/LU>

namespace xfeat {

// p_source = A p_frame with A = [to_source_x 0 x0; 0 to_source_y y0; 0 0 1], so H becomes
// A H A^-1 (scaled to H22 = 1 as the tracker reports it).
void to_source_pixels(const capture::SourceGeometry& g, TrackFrame* f) {
  for (int i = 0; i < f->count; ++i) {
    TrackedPoint& p = f->points[i];
    p.x = g.x0 + p.x * g.to_source_x;
    p.y = g.y0 + p.y * g.to_source_y;
    p.prev_x = g.x0 + p.prev_x * g.to_source_x;
    p.prev_y = g.y0 + p.prev_y * g.to_source_y;
  }
  if (!f->has_homography) return;
  Eigen::Matrix3d a;
  a << g.to_source_x, 0, g.x0, 0, g.to_source_y, g.y0, 0, 0, 1;
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> h(f->homography);
  const Eigen::Matrix3d in_source = a * h * a.inverse();
  h = in_source / in_source(2, 2);
}

}  // namespace xfeat
