#include "platform/capture/capture_thread.h"

#include <chrono>
#include <system_error>

#include "platform/capture/wait_interrupt.h"

namespace xfeat::capture {
namespace {
constexpr int kInterruptCheckMs = 50;  // how soon acquire() notices a requested stop
}  // namespace

CaptureThread::CaptureThread(FrameSource& source) : CaptureThread(source, Options{}) {}

CaptureThread::CaptureThread(FrameSource& source, Options options) : source_(source), options_(options) {}

CaptureThread::~CaptureThread() { stop(); }

Status CaptureThread::start() {
  stop();
  if (options_.max_held_frames < 1) {
    return Status::error("%s: max_held_frames must be at least 1", source_.describe());
  }
  const int w = source_.frame_width(), h = source_.frame_height();
  if (w <= 0 || h <= 0) return Status::error("%s: frame size %dx%d is not positive", source_.describe(), w, h);
  // Filling + newest + held: the source never has to wait for a free slot.
  slots_.assign(static_cast<size_t>(options_.max_held_frames) + 2, Slot{});
  for (Slot& slot : slots_) {
    slot.pixels.assign(static_cast<size_t>(w) * h, 0);
    slot.frame.image = image::GrayView{slot.pixels.data(), w, h, w};
  }
  ready_slot_ = -1;
  held_count_ = 0;
  stop_requested_ = false;
  finished_ = false;
  source_status_ = Status::ok();
  have_sequence_ = false;
  stats_ = CaptureStats{};

  Status s = source_.start();
  if (!s) return s;
  try {
    thread_ = std::thread(&CaptureThread::run, this);
  } catch (const std::system_error& e) {
    source_.stop();
    return Status::error("%s: cannot start the capture thread: %s", source_.describe(), e.what());
  }
  running_ = true;
  return Status::ok();
}

int CaptureThread::free_slot_locked() const {
  for (size_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].state == SlotState::kFree) return static_cast<int>(i);
  }
  return -1;  // unreachable while held_count_ <= max_held_frames
}

void CaptureThread::run() {
  CapturedFrame frame;
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (stop_requested_) break;
    // The source writes into the free slot itself (FrameSource::next_into): no copy here.
    const int index = free_slot_locked();
    Slot& slot = slots_[static_cast<size_t>(index)];
    slot.state = SlotState::kFilling;
    lock.unlock();

    const int w = slot.frame.image.width;
    Status s = source_.next_into(&frame, slot.pixels.data(), w, options_.source_timeout_ms);
    lock.lock();
    if (!s || frame.end_of_stream) {
      slot.state = SlotState::kFree;
      source_status_ = s;
      break;
    }
    if (frame.image.width != w || frame.image.height != slot.frame.image.height ||
        frame.image.data != slot.pixels.data()) {
      slot.state = SlotState::kFree;
      source_status_ = Status::error("%s: frame is %dx%d, expected %dx%d in the ring slot", source_.describe(),
                                     frame.image.width, frame.image.height, w, slot.frame.image.height);
      break;
    }
    slot.frame.t_capture_us = frame.t_capture_us;
    slot.frame.sequence = frame.sequence;
    slot.frame.source = frame.source;
    slot.frame.end_of_stream = false;

    if (have_sequence_ && frame.sequence > last_sequence_ + 1) stats_.source_gaps += frame.sequence - last_sequence_ - 1;
    have_sequence_ = true;
    last_sequence_ = frame.sequence;
    ++stats_.captured;
    if (ready_slot_ >= 0) {  // nobody took the previous frame: the newer one replaces it
      slots_[static_cast<size_t>(ready_slot_)].state = SlotState::kFree;
      ++stats_.dropped;
    }
    slot.state = SlotState::kReady;
    ready_slot_ = index;
    lock.unlock();
    frame_ready_.notify_all();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finished_ = true;
  }
  frame_ready_.notify_all();
}

Status CaptureThread::acquire(CapturedFrame* out, int timeout_ms) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!running_) return Status::error("%s: acquire() without a running capture thread", source_.describe());
  if (held_count_ >= options_.max_held_frames) {
    return Status::error("%s: acquire() while holding %d frame(s); release one first", source_.describe(),
                         held_count_);
  }
  // A signal handler cannot notify a condition variable, so a requested stop (wait_interrupt.h)
  // is checked every kInterruptCheckMs.
  auto has_news = [this] { return ready_slot_ >= 0 || finished_ || waits_interrupted(); };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!has_news()) {
    auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(kInterruptCheckMs);
    if (timeout_ms >= 0 && until > deadline) until = deadline;
    if (!frame_ready_.wait_until(lock, until, has_news) && timeout_ms >= 0 &&
        std::chrono::steady_clock::now() >= deadline) {
      return Status::error("%s: no new frame within %d ms (timed out)", source_.describe(), timeout_ms);
    }
  }
  if (ready_slot_ < 0 && !finished_) {  // interrupted: a requested stop ends the stream
    *out = CapturedFrame{};
    out->end_of_stream = true;
    return Status::ok();
  }
  if (ready_slot_ < 0) {  // finished, and the last frame was taken already
    if (!source_status_) return source_status_;
    *out = CapturedFrame{};
    out->end_of_stream = true;
    return Status::ok();
  }
  Slot& slot = slots_[static_cast<size_t>(ready_slot_)];
  slot.state = SlotState::kHeld;
  ready_slot_ = -1;
  ++held_count_;
  ++stats_.delivered;
  *out = slot.frame;
  return Status::ok();
}

void CaptureThread::release(const CapturedFrame& frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Slot& slot : slots_) {
    if (slot.state == SlotState::kHeld && slot.pixels.data() == frame.image.data) {
      slot.state = SlotState::kFree;
      --held_count_;
      return;
    }
  }
}

void CaptureThread::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = true;
  }
  if (thread_.joinable()) thread_.join();
  if (running_) source_.stop();
  std::lock_guard<std::mutex> lock(mutex_);
  running_ = false;
  held_count_ = 0;
  ready_slot_ = -1;
  for (Slot& slot : slots_) slot.state = SlotState::kFree;
}

CaptureStats CaptureThread::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace xfeat::capture
