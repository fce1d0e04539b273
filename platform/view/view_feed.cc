#include "platform/view/view_feed.h"

#include <algorithm>
#include <ctime>
#include <cstring>

#include "platform/capture/monotonic_clock.h"

namespace xfeat::view {
namespace {

int64_t thread_cpu_ns() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

}  // namespace

ViewFeed::ViewFeed(int max_width, int max_height, int capacity) : max_width_(max_width), max_height_(max_height) {
  for (auto& slot : slots_) slot = std::make_unique<ViewFrame>(max_width, max_height, capacity);
}

bool ViewFeed::publish(const image::GrayView& image, const TrackFrame& tracks, const FrameFacts& facts) {
  if (image.width > max_width_ || image.height > max_height_ || image.width < 1 || image.height < 1) return false;
  // The tracking thread's CPU time, not the wall clock: on a loaded machine a preemption in the
  // middle of the copy would otherwise count as cost.
  const int64_t start_ns = thread_cpu_ns();
  ViewFrame& f = *slots_[back_];
  f.width = image.width;
  f.height = image.height;
  for (int y = 0; y < image.height; ++y) std::memcpy(f.pixels.get() + static_cast<size_t>(y) * image.width, image.row(y), image.width);
  TrackFrame& t = f.tracks;
  t.frame = tracks.frame;
  t.t_capture_us = tracks.t_capture_us;
  t.latency_ms = tracks.latency_ms;
  t.count = std::min(tracks.count, t.capacity());
  std::copy(tracks.points.begin(), tracks.points.begin() + t.count, t.points.begin());
  t.has_homography = tracks.has_homography;
  std::copy(tracks.homography, tracks.homography + 9, t.homography);
  t.has_confidence = tracks.has_confidence;
  f.facts = facts;
  f.published_us = capture::monotonic_us();
  // Release: the server sees the slot's contents once it sees the index.
  back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & ~kFresh;
  publish_ns_.fetch_add(static_cast<uint64_t>(thread_cpu_ns() - start_ns), std::memory_order_relaxed);
  published_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

const ViewFrame* ViewFeed::take() {
  if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return nullptr;
  front_ = middle_.exchange(front_, std::memory_order_acq_rel) & ~kFresh;
  return slots_[front_].get();
}

}  // namespace xfeat::view
