// `xfeat track --view HOST:PORT`: a TrackSession observer that hands every tracked frame to the
// live view's server (platform/view/view_server.h). On the tracking thread it only copies the
// frame and its tracks into a preallocated slot (no allocation, no lock, no waiting); everything
// else (JPEG, HTTP, slow browsers) happens on the server's thread.
//
//   LiveView view;
//   Status s = view.start(view_options, session);  // after session.open()
//   session.add_observer(&view);
//   ... session.step() ...
//   view.stop();
//   view.print_summary(stderr);
#pragma once

#include <cstdio>
#include <memory>

#include "xfeat/pipeline.h"
#include "platform/view/view_server.h"

namespace xfeat {

class LiveView final : public FrameObserver {
 public:
  // Starts the server for an opened `session`'s frame size and capacity. `reference_mode`: the
  // session tracks to a reference frame (records carry the homography).
  Status start(const view::ViewOptions& options, const TrackSession& session, bool reference_mode);
  void on_frame(const TrackedFrameView& frame) override;
  void stop();
  // One line: where it served, view frames, JPEG size and time, frames lost by slow clients, and
  // what publishing cost the tracking thread.
  void print_summary(FILE* out) const;
  const char* url() const { return server_ ? server_->url() : "?"; }

 private:
  std::unique_ptr<view::ViewServer> server_;
  view::FrameFacts facts_;
  uint32_t max_track_id_ = 0;
  bool any_track_ = false;
};

}  // namespace xfeat
