#include "pipeline/frame_feed.h"

#include "platform/capture/frame_source_uri.h"
#include "platform/capture/open_frame_source.h"

namespace xfeat {
namespace {
constexpr int kTimeoutMs = 5000;  // no frame for this long is an error
}  // namespace

Status FrameFeed::open(const std::string& uri, int w, int h) {
  capture::FrameSourceUri parsed;
  Status s = capture::parse_frame_source_uri(uri, &parsed);
  if (s) s = capture::open_frame_source(uri, w, h, &source_);
  live_ = parsed.kind == capture::SourceKind::kV4l2 || parsed.kind == capture::SourceKind::kLibcamera;
  if (!s) return s;
  if (live_) {
    thread_ = std::make_unique<capture::CaptureThread>(*source_);
    return thread_->start();
  }
  return source_->start();
}

Status FrameFeed::next(capture::CapturedFrame* frame) {
  return live_ ? thread_->acquire(frame, kTimeoutMs) : source_->next(frame, kTimeoutMs);
}

void FrameFeed::release(const capture::CapturedFrame& frame) {
  if (live_) thread_->release(frame);
}

void FrameFeed::stop() {
  if (thread_) thread_->stop();
  if (source_) source_->stop();
}

uint64_t FrameFeed::dropped() const { return thread_ ? thread_->stats().dropped : 0; }

const char* FrameFeed::describe() const { return source_ ? source_->describe() : "?"; }

}  // namespace xfeat
