// The hand-over from the tracking thread to the view server's thread: a triple buffer of
// ViewFrames. publish() copies the newest frame into the slot only the tracker owns and swaps it
// in with one atomic exchange; take() swaps the newest published slot out. Neither side ever
// waits for the other, and the newest frame wins: frames published faster than the server takes
// them replace each other unseen (the view's rate, not a loss). No allocation after construction.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "platform/view/view_frame.h"

namespace xfeat::view {

class ViewFeed {
 public:
  // Frames up to max_width x max_height, up to `capacity` tracks each.
  ViewFeed(int max_width, int max_height, int capacity);

  // Tracking thread only. Copies `image` (at most the size given at construction; larger frames
  // are not published) and the first tracks.count points. Returns false for a frame too large.
  bool publish(const image::GrayView& image, const TrackFrame& tracks, const FrameFacts& facts);

  // Server thread only: the newest frame published since the last take(), or nullptr. Valid until
  // the next take().
  const ViewFrame* take();

  // CPU time publish() took on the tracking thread (the view's whole cost there).
  double publish_seconds() const { return publish_ns_.load(std::memory_order_relaxed) * 1e-9; }
  uint64_t published() const { return published_.load(std::memory_order_relaxed); }

 private:
  static constexpr int kFresh = 4;  // flag in middle_: the slot there has not been taken yet
  std::unique_ptr<ViewFrame> slots_[3];
  int max_width_, max_height_;
  int back_ = 0;                   // tracking thread's slot
  int front_ = 1;                  // server thread's slot
  std::atomic<int> middle_{2};     // the slot between them, | kFresh when it holds a new frame
  std::atomic<uint64_t> publish_ns_{0};
  std::atomic<uint64_t> published_{0};
};

}  // namespace xfeat::view
