#include "pipeline/live_view.h"

namespace xfeat {

Status LiveView::start(const view::ViewOptions& options, const TrackSession& session, bool reference_mode) {
  facts_.reference_mode = reference_mode;
  return view::ViewServer::start(options, session.frame_width(), session.frame_height(), session.capacity(), &server_);
}

void LiveView::on_frame(const TrackedFrameView& frame) {
  if (!server_) return;
  ++facts_.frames_tracked;
  facts_.points_tracked += static_cast<uint64_t>(frame.tracks.count);
  // Ids are handed out in increasing order and never reused: the largest seen + 1 counts them.
  for (int i = 0; i < frame.tracks.count; ++i) {
    const uint32_t id = frame.tracks.points[i].track_id;
    if (!any_track_ || id > max_track_id_) max_track_id_ = id;
    any_track_ = true;
  }
  facts_.track_ids = any_track_ ? uint64_t{max_track_id_} + 1 : 0;
  facts_.source = frame.source;
  facts_.extract_ms = static_cast<float>(frame.track_ms);
  server_->feed().publish(frame.image, frame.tracks, facts_);
}

void LiveView::stop() {
  if (server_) server_->stop();
}

void LiveView::print_summary(FILE* out) const {
  if (!server_) return;
  const view::ViewCounters c = server_->counters();
  std::fprintf(out,
               "  view %s: %llu view frames (JPEG %.1f kB, %.2f ms each on the view thread), %llu sent over %llu "
               "stream connections, %llu lost by slow clients, %llu requests refused; %.1f us per frame on the tracking "
               "thread\n",
               server_->url(), static_cast<unsigned long long>(c.view_frames),
               c.view_frames ? c.jpeg_bytes / 1024.0 / c.view_frames : 0.0,
               c.view_frames ? c.jpeg_seconds * 1e3 / c.view_frames : 0.0,
               static_cast<unsigned long long>(c.frames_sent), static_cast<unsigned long long>(c.viewers_served),
               static_cast<unsigned long long>(c.frames_lost), static_cast<unsigned long long>(c.refused),
               c.published ? c.publish_seconds * 1e6 / c.published : 0.0);
}

}  // namespace xfeat
