// A FrameSource for CaptureThread tests: frame n is filled with the value n & 0xff and has
// sequence n. It can be gated (each frame waits for a permit from the test, so the test decides
// exactly how many frames exist at any moment), paced (a fixed interval per frame), and can end
// with end-of-stream or with an error after a number of frames. No allocation after start().
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

#include "xfeat/frame_source.h"

namespace xfeat::capture::testing {

class ScriptedFrameSource final : public FrameSource {
 public:
  ScriptedFrameSource(int w, int h, uint64_t frame_count) : w_(w), h_(h), frame_count_(frame_count) {}

  // Configuration, before start().
  bool gated = false;             // next() waits for allow()
  int interval_us = 0;            // pacing between frames
  bool fail_at_end = false;       // after frame_count frames: an error instead of end of stream
  bool fail_start = false;

  void allow(int frames) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      permits_ += frames;
    }
    cv_.notify_all();
  }
  // Ends the stream now (unblocks a gated next()).
  void finish() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      finished_ = true;
    }
    cv_.notify_all();
  }

  Status start() override {
    if (fail_start) return Status::error("scripted: start refused");
    pixels_.assign(static_cast<size_t>(w_) * h_, 0);
    next_ = 0;
    started_ = true;
    return Status::ok();
  }

  Status next(CapturedFrame* out, int timeout_ms) override {
    if (gated) {
      std::unique_lock<std::mutex> lock(mutex_);
      if (!cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms), [this] { return permits_ > 0 || finished_; })) {
        return Status::error("scripted: no frame within %d ms (timed out)", timeout_ms);
      }
      if (!finished_) --permits_;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (finished_) next_ = frame_count_;
    }
    if (next_ >= frame_count_) {
      if (fail_at_end) return Status::error("scripted: device removed after %llu frames", static_cast<unsigned long long>(next_));
      *out = CapturedFrame{};
      out->end_of_stream = true;
      return Status::ok();
    }
    if (interval_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(interval_us));
    std::memset(pixels_.data(), static_cast<int>(next_ & 0xff), pixels_.size());
    out->image = image::GrayView{pixels_.data(), w_, h_, w_};
    out->t_capture_us = static_cast<int64_t>(next_) * 1000;
    out->sequence = next_++;
    out->end_of_stream = false;
    return Status::ok();
  }

  void stop() override { started_ = false; ++stop_calls; }
  const char* describe() const override { return "scripted"; }
  int frame_width() const override { return w_; }
  int frame_height() const override { return h_; }

  int stop_calls = 0;

 private:
  const int w_, h_;
  const uint64_t frame_count_;
  std::vector<uint8_t> pixels_;
  uint64_t next_ = 0;
  bool started_ = false;
  std::mutex mutex_;
  std::condition_variable cv_;
  int permits_ = 0;
  bool finished_ = false;
};

}  // namespace xfeat::capture::testing
