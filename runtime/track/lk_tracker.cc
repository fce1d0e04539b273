#include "runtime/track/lk_tracker.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "runtime/kernels/generic/kernels.h"
#include "runtime/threads/thread_pool.h"
#include "runtime/track/begin_track_frame.h"
#if defined(__aarch64__)
#include "runtime/kernels/arm/kernels_neon.h"
#endif

namespace xfeat {
namespace {

float dot64(const float* a, const float* b) {
  float s = 0;
  for (int k = 0; k < kDescriptorDim; ++k) s += a[k] * b[k];
  return s;
}

void set_identity(double* m) {
  const double identity[6] = {1, 0, 0, 0, 1, 0};
  std::copy_n(identity, 6, m);
}

}  // namespace

RansacOptions LkTrackerOptions::recovery_defaults() {
  RansacOptions o;
  o.threshold_px = 3.0;
  o.max_iterations = 500;
  return o;
}

RansacOptions LkTrackerOptions::verification_defaults() {
  RansacOptions o;
  o.threshold_px = 1.0;
  o.max_iterations = 200;
  return o;
}

LkTracker::LkTracker(const LkTrackerOptions& options, ThreadPool* pool)
    : options_(options),
      pyramids_{ImagePyramid(options.max_width, options.max_height, options.levels,
                             kernels::lk_required_pad(std::max(options.lk.half_window, 1))),
                ImagePyramid(options.max_width, options.max_height, options.levels,
                             kernels::lk_required_pad(std::max(options.lk.half_window, 1)))},
      pool_(pool),
      parts_(pool ? pool->threads() : 1),
#if defined(__aarch64__)  // the aarch64 build compiles the NEON kernels (runtime/kernels/CMakeLists.txt)
      template_(&kernels::f32_lk_template__neon_x4),
      iterate_(&kernels::f32_lk_iterate__neon_x4),
#else
      template_(&kernels::f32_lk_template__generic),
      iterate_(&kernels::f32_lk_iterate__generic),
#endif
      keypoint_grid_(std::max(options.capacity, 0), options.max_width, options.max_height,
                     std::max(options.match_radius_px, 4.0f)),
      track_grid_(std::clamp(options.max_tracks, 0, std::max(options.capacity, 0)), options.max_width,
                  options.max_height, std::max(options.min_track_distance_px, 4.0f)),
      matcher_(std::max(options.capacity, 0), pool),
      matches_(std::max(options.capacity, 0)),
      verifier_(std::clamp(options.max_tracks, 0, std::max(options.capacity, 0))) {
  options_.capacity = std::max(options_.capacity, 0);
  options_.max_tracks = std::clamp(options_.max_tracks, 0, options_.capacity);
  options_.lk.half_window = std::max(options_.lk.half_window, 1);
  options_.coarse_half_window = std::clamp(options_.coarse_half_window, 1, options_.lk.half_window);
  scratch_.resize(static_cast<size_t>(parts_) * kernels::lk_template_scratch_floats(options_.lk.half_window));
  const size_t tracks = static_cast<size_t>(options_.max_tracks);
  x_.resize(tracks), y_.resize(tracks), new_x_.resize(tracks), new_y_.resize(tracks);
  descriptors_.resize(tracks * kDescriptorDim);
  ids_.resize(tracks), ages_.resize(tracks), unconfirmed_.resize(tracks);
  refine_.resize(tracks), alive_.resize(tracks);
  claimed_.resize(static_cast<size_t>(options_.capacity));
  // Cells of side d / sqrt(2) hold at most one of a set of points d apart.
  spacing_cell_ = std::max(options_.min_track_distance_px / std::sqrt(2.0f), 1.0f);
  spacing_cols_ = static_cast<int>(std::ceil(std::max(options_.max_width, 1) / spacing_cell_));
  spacing_rows_ = static_cast<int>(std::ceil(std::max(options_.max_height, 1) / spacing_cell_));
  new_owner_.resize(static_cast<size_t>(spacing_cols_) * spacing_rows_);
  p0_.resize(tracks), p1_.resize(tracks), verified_track_.resize(tracks), inliers_.resize(tracks);
}

void LkTracker::reset() {
  track_count_ = 0;
  has_prev_ = false;
  set_identity(motion_);
}

bool LkTracker::refine(const ImagePyramid& from, const ImagePyramid& to, int levels, float px, float py, float gx,
                       float gy, float* scratch, float* qx, float* qy) const {
  levels = std::min({levels, from.levels(), to.levels()});
  const float top = 1.0f / static_cast<float>(1 << (levels - 1));
  float dx = (gx - px) * top, dy = (gy - py) * top;  // displacement on the current level
  // The first level starts from the prediction, where a short step need not mean convergence
  // (far from the optimum the linearisation is poor): it iterates to a quarter of epsilon. The finer
  // levels start within reach of the optimum and stop at epsilon, which sets the precision.
  kernels::LkParams first = options_.lk;
  first.epsilon /= 4;
  bool first_level = true;
  kernels::LkTemplate t;
  kernels::LkResult r;
  for (int l = levels - 1; l >= 0; --l) {
    const float s = 1.0f / static_cast<float>(1 << l);
    const float lx = px * s, ly = py * s;
    const kernels::LkPlane& a = from.level(l);
    if (!kernels::lk_in_view(a, lx, ly)) return false;
    template_(a, lx, ly, l > 0 ? options_.coarse_half_window : options_.lk.half_window, scratch, &t);
    if (t.degenerate && l > 0) {  // a flat coarse level: carry the displacement down
      dx *= 2, dy *= 2;
      continue;
    }
    iterate_(to.level(l), t, lx + dx, ly + dy, first_level ? first : options_.lk, &r);
    first_level = false;
    if (r.status == kernels::kLkOutOfView || r.status == kernels::kLkDegenerate) return false;
    // A level that ends on a patch unlike the template converged elsewhere (a neighbouring
    // minimum): the finer levels would only refine the mistake.
    if (!(r.correlation >= options_.min_correlation)) return false;
    dx = r.x - lx, dy = r.y - ly;
    if (l > 0) dx *= 2, dy *= 2;
  }
  *qx = px + dx, *qy = py + dy;
  return inside(to, *qx, *qy) && t.min_eigenvalue >= options_.min_eigenvalue;
}

bool LkTracker::inside(const ImagePyramid& frame, float x, float y) const {
  const float b = options_.border_px;
  return x >= b && y >= b && x <= static_cast<float>(frame.width() - 1) - b && y <= static_cast<float>(frame.height() - 1) - b;
}

bool LkTracker::propagate(int i, float* scratch) {
  const float x = x_[i], y = y_[i], gx = new_x_[i], gy = new_y_[i];
  const ImagePyramid& prev = pyramids_[prev_];
  const ImagePyramid& cur = pyramids_[1 - prev_];
  float qx, qy, bx, by;
  if (!refine(prev, cur, options_.levels, x, y, gx, gy, scratch, &qx, &qy)) return false;
  // Backward from the refined point, on the finest fb_levels, starting where the track was: a
  // forward step gone wrong lands on a patch that does not lead back there. (Carrying the
  // prediction's error back into the guess instead costs the backward refinement as many
  // iterations as the forward one, for a check measured no stricter on the dev sets.)
  if (!refine(cur, prev, options_.fb_levels, qx, qy, x, y, scratch, &bx, &by)) return false;
  const float fb2 = (bx - x) * (bx - x) + (by - y) * (by - y);
  if (!(fb2 <= options_.max_fb_error_px * options_.max_fb_error_px)) return false;
  new_x_[i] = qx, new_y_[i] = qy;
  return true;
}

void LkTracker::propagate_tracks() {
  // Part p refines tracks p, p + parts, ...: tracks of one age (and cost) sit together in the table,
  // so interleaving balances the parts better than contiguous ranges.
  const size_t scratch_floats = kernels::lk_template_scratch_floats(options_.lk.half_window);
  const auto parts = [&](int first, int last) {
    for (int p = first; p < last; ++p) {
      float* scratch = scratch_.data() + static_cast<size_t>(p) * scratch_floats;
      for (int i = p; i < track_count_; i += parts_) {
        if (refine_[i]) alive_[i] = propagate(i, scratch);
      }
    }
  };
  parallel_for_or_inline(pool_, parts_, 1, parts);
}

void LkTracker::recover(const Features& current) {
  if (!matcher_.match(descriptors_.data(), track_count_, current.descriptors.data(), current.count, &matches_,
                      options_.min_cossim)) {
    return;
  }
  const int n = matches_.count;
  constexpr int kMinMatches = 12;  // fewer are mostly chance matches on a frame with nothing in common
  if (n < kMinMatches) return;
  for (int k = 0; k < n; ++k) {
    const Match& m = matches_.pairs[k];
    p0_[k] = Eigen::Vector2d(x_[m.i0], y_[m.i0]);
    p1_[k] = Eigen::Vector2d(current.xy[2 * static_cast<size_t>(m.i1)], current.xy[2 * static_cast<size_t>(m.i1) + 1]);
  }
  RansacResult result;
  if (!verifier_.estimate(GeometryModel::kHomography, options_.recovery_ransac, p0_.data(), p1_.data(), n, &result,
                          inliers_.data()) ||
      !result.found || result.inlier_count < kMinMatches) {
    return;
  }
  // The lost tracks again, from their homography predictions.
  const Eigen::Matrix3d& h = result.model;
  for (int i = 0; i < track_count_; ++i) {
    const Eigen::Vector3d p = h * Eigen::Vector3d(x_[i], y_[i], 1.0);
    refine_[i] = !alive_[i] && std::fabs(p.z()) > 1e-9;
    if (!refine_[i]) continue;
    new_x_[i] = static_cast<float>(p.x() / p.z()), new_y_[i] = static_cast<float>(p.y() / p.z());
  }
  propagate_tracks();
}

void LkTracker::associate(const Features& current) {
  keypoint_grid_.build(current.xy.data(), current.xy.data() + 1, 2, current.count);
  const float radius = options_.match_radius_px, r2 = radius * radius;
  for (int i = 0; i < track_count_; ++i) {
    if (!alive_[i]) continue;
    const float x = new_x_[i], y = new_y_[i];
    const float* d = descriptors_.data() + static_cast<size_t>(i) * kDescriptorDim;
    int best = -1;
    float best_d2 = r2;
    keypoint_grid_.for_each_near(x, y, radius, [&](int k) {
      if (claimed_[k]) return;
      const float ex = current.xy[2 * static_cast<size_t>(k)] - x, ey = current.xy[2 * static_cast<size_t>(k) + 1] - y;
      const float d2 = ex * ex + ey * ey;
      if (d2 > best_d2 || (d2 == best_d2 && best >= 0)) return;
      if (dot64(d, current.descriptors.data() + static_cast<size_t>(k) * kDescriptorDim) < options_.min_cossim) return;
      best = k, best_d2 = d2;
    });
    if (best >= 0) {
      claimed_[best] = 1;
      std::copy_n(current.descriptors.data() + static_cast<size_t>(best) * kDescriptorDim, kDescriptorDim,
                  descriptors_.data() + static_cast<size_t>(i) * kDescriptorDim);
      unconfirmed_[i] = 0;
    } else if (++unconfirmed_[i] > options_.max_unconfirmed) {
      alive_[i] = 0;
    }
  }
}

Status LkTracker::verify() {
  int n = 0;
  for (int i = 0; i < track_count_; ++i) {
    if (!alive_[i]) continue;
    p0_[n] = Eigen::Vector2d(x_[i], y_[i]);
    p1_[n] = Eigen::Vector2d(new_x_[i], new_y_[i]);
    verified_track_[n++] = i;
  }
  if (options_.verification == GeometryModel::kNone || n < minimal_sample_size(options_.verification)) {
    return Status::ok();
  }
  RansacResult result;
  if (Status s = verifier_.estimate(options_.verification, options_.ransac, p0_.data(), p1_.data(), n, &result,
                                    inliers_.data());
      !s) {
    return s;
  }
  if (!result.found) return Status::ok();  // nothing to verify against: keep them
  for (int k = 0; k < n; ++k) {
    if (!inliers_[k]) alive_[verified_track_[k]] = 0;
  }
  return Status::ok();
}

void LkTracker::fit_motion() {
  // Least-squares affine (x, y) -> (new_x, new_y) about the centroid, in double.
  double cx = 0, cy = 0;
  int n = 0;
  for (int i = 0; i < track_count_; ++i) {
    if (alive_[i]) cx += x_[i], cy += y_[i], ++n;
  }
  set_identity(motion_);
  constexpr int kMinPoints = 6;
  if (n < kMinPoints) return;
  cx /= n, cy /= n;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d bx = Eigen::Vector3d::Zero(), by = Eigen::Vector3d::Zero();
  for (int i = 0; i < track_count_; ++i) {
    if (!alive_[i]) continue;
    const Eigen::Vector3d v(x_[i] - cx, y_[i] - cy, 1.0);
    a += v * v.transpose();
    bx += v * new_x_[i];
    by += v * new_y_[i];
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(a);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-9)) return;
  const Eigen::Vector3d mx = ldlt.solve(bx), my = ldlt.solve(by);
  if (!mx.allFinite() || !my.allFinite()) return;
  // Back from centred coordinates: x' = m0 (x - cx) + m1 (y - cy) + m2.
  motion_[0] = mx[0], motion_[1] = mx[1], motion_[2] = mx[2] - mx[0] * cx - mx[1] * cy;
  motion_[3] = my[0], motion_[4] = my[1], motion_[5] = my[2] - my[0] * cx - my[1] * cy;
}

void LkTracker::start_tracks(const Features& current) {
  track_grid_.build(x_.data(), y_.data(), 1, track_count_);
  std::fill(new_owner_.begin(), new_owner_.end(), -1);
  const float d = options_.min_track_distance_px, d2 = d * d;
  const int reach = static_cast<int>(std::ceil(d / spacing_cell_));
  for (int k = 0; k < current.count && track_count_ < options_.max_tracks; ++k) {
    if (claimed_[k]) continue;
    const float kx = current.xy[2 * static_cast<size_t>(k)], ky = current.xy[2 * static_cast<size_t>(k) + 1];
    if (!inside(pyramids_[prev_], kx, ky)) continue;  // this frame's pyramid, once update() swapped
    bool crowded = false;
    track_grid_.for_each_near(kx, ky, d, [&](int i) {
      crowded = crowded || (x_[i] - kx) * (x_[i] - kx) + (y_[i] - ky) * (y_[i] - ky) < d2;
    });
    if (crowded) continue;
    const int cx = std::min(static_cast<int>(kx / spacing_cell_), spacing_cols_ - 1);
    const int cy = std::min(static_cast<int>(ky / spacing_cell_), spacing_rows_ - 1);
    for (int r = std::max(cy - reach, 0); r <= std::min(cy + reach, spacing_rows_ - 1) && !crowded; ++r)
      for (int c = std::max(cx - reach, 0); c <= std::min(cx + reach, spacing_cols_ - 1) && !crowded; ++c) {
        const int j = new_owner_[static_cast<size_t>(r) * spacing_cols_ + c];
        if (j < 0) continue;
        const float ex = current.xy[2 * static_cast<size_t>(j)] - kx, ey = current.xy[2 * static_cast<size_t>(j) + 1] - ky;
        crowded = ex * ex + ey * ey < d2;
      }
    if (crowded) continue;
    new_owner_[static_cast<size_t>(cy) * spacing_cols_ + cx] = k;
    const int t = track_count_++;
    x_[t] = kx, y_[t] = ky;
    std::copy_n(current.descriptors.data() + static_cast<size_t>(k) * kDescriptorDim, kDescriptorDim,
                descriptors_.data() + static_cast<size_t>(t) * kDescriptorDim);
    ids_[t] = kNoTrackId, ages_[t] = 0, unconfirmed_[t] = 0;
  }
}

Status LkTracker::update(const Features& current, const image::GrayView& frame, TrackFrame* out) {
  if (Status s = begin_track_frame("LkTracker::update", options_.capacity, out); !s) return s;
  if (current.count < 0 || current.count > current.capacity() || current.count > options_.capacity) {
    return Status::error("LkTracker: the frame has %d keypoints, tracker capacity %d", current.count,
                         options_.capacity);
  }
  if (next_track_id_ > kNoTrackId - static_cast<TrackId>(options_.max_tracks)) {
    return Status::error("LkTracker::update: track ids exhausted");
  }
  const int cur = 1 - prev_;
  if (has_prev_ && (frame.width != pyramids_[prev_].width() || frame.height != pyramids_[prev_].height())) reset();
  if (Status s = pyramids_[cur].build(frame, pool_); !s) return s;
  out->frame = frame_index_++;
  std::fill_n(claimed_.begin(), current.count, 0);

  if (has_prev_ && track_count_ > 0) {
    const double* m = motion_;
    for (int i = 0; i < track_count_; ++i) {  // step 1: the prediction
      const float x = x_[i], y = y_[i];
      new_x_[i] = static_cast<float>(m[0] * x + m[1] * y + m[2]);
      new_y_[i] = static_cast<float>(m[3] * x + m[4] * y + m[5]);
      refine_[i] = 1;
    }
    propagate_tracks();
    int survivors = 0;
    for (int i = 0; i < track_count_; ++i) survivors += alive_[i];
    if (survivors < options_.recovery_fraction * track_count_) recover(current);
    associate(current);
    if (Status s = verify(); !s) return s;
    fit_motion();
    int kept = 0;
    for (int i = 0; i < track_count_; ++i) {
      if (!alive_[i]) continue;
      if (ids_[i] == kNoTrackId) ids_[i] = next_track_id_++;
      TrackedPoint& p = out->points[out->count++];
      p.track_id = ids_[i];
      p.x = new_x_[i], p.y = new_y_[i];
      p.prev_x = x_[i], p.prev_y = y_[i];
      p.age = ++ages_[i];
      p.inlier = true;
      p.confidence = 0.0f;
      x_[kept] = new_x_[i], y_[kept] = new_y_[i];
      if (kept != i) {
        std::copy_n(descriptors_.data() + static_cast<size_t>(i) * kDescriptorDim, kDescriptorDim,
                    descriptors_.data() + static_cast<size_t>(kept) * kDescriptorDim);
      }
      ids_[kept] = ids_[i], ages_[kept] = ages_[i], unconfirmed_[kept] = unconfirmed_[i];
      ++kept;
    }
    track_count_ = kept;
  } else {
    set_identity(motion_);
  }
  prev_ = cur;
  has_prev_ = true;
  start_tracks(current);
  return Status::ok();
}

}  // namespace xfeat
