#include "pipeline/frame_feed.h"

#include "platform/capture/frame_source_uri.h"
#include "xfeat/open_frame_source.h"

namespace xfeat {
namespace {
// A camera's own timeout comes first, so its error (naming the device) is the one reported.
constexpr int kCameraErrorMarginMs = 1000;
}  // namespace

Status FrameFeed::open(const std::string& uri, int w, int h, const capture::SourceOptions& options,
                       int timeout_ms) {
  timeout_ms_ = timeout_ms;
  capture::FrameSourceUri parsed;
  Status s = capture::parse_frame_source_uri(uri, &parsed);
  if (s) s = capture::open_frame_source(uri, w, h, &source_, options);
  live_ = parsed.kind == capture::SourceKind::kV4l2 || parsed.kind == capture::SourceKind::kLibcamera;
  if (!s) return s;
  if (live_) {
    capture::CaptureThread::Options thread_options;
    thread_options.source_timeout_ms = timeout_ms;
    thread_ = std::make_unique<capture::CaptureThread>(*source_, thread_options);
    return thread_->start();
  }
  return source_->start();
}

Status FrameFeed::next(capture::CapturedFrame* frame) {
  return live_ ? thread_->acquire(frame, timeout_ms_ + kCameraErrorMarginMs) : source_->next(frame, timeout_ms_);
}

void FrameFeed::release(const capture::CapturedFrame& frame) {
  if (live_) thread_->release(frame);
}

Status FrameFeed::rewind(capture::CapturedFrame* frame) {
  if (live_) return Status::error("a camera cannot start over");
  source_->stop();
  Status s = source_->start();
  return s ? next(frame) : s;
}

void FrameFeed::stop() {
  if (thread_) thread_->stop();
  if (source_) source_->stop();
}

uint64_t FrameFeed::dropped() const { return thread_ ? thread_->stats().dropped : 0; }

const char* FrameFeed::describe() const { return source_ ? source_->describe() : "?"; }

}  // namespace xfeat
