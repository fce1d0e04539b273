// Runs a FrameSource on its own thread, so capture never waits for the network and the network
// always sees the newest frame. Frames land in a small ring allocated by start():
//
//   one slot being filled by the source, one holding the newest finished frame, and up to
//   max_held_frames slots the consumer holds between acquire() and release().
//
// A finished frame the consumer did not take before a newer one finished is dropped and counted.
// Source errors and end of stream reach the consumer through acquire() after the last frame.
//
//   CaptureThread capture(*source);
//   Status s = capture.start();
//   CapturedFrame frame;
//   while (s && (s = capture.acquire(&frame, 2000)) && !frame.end_of_stream) {
//     use(frame.image);
//     capture.release(frame);
//   }
//   capture.stop();
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "xfeat/frame_source.h"
#include "xfeat/status.h"

namespace xfeat::capture {

struct CaptureStats {
  uint64_t captured = 0;     // frames the source delivered
  uint64_t delivered = 0;    // frames acquire() handed out
  uint64_t dropped = 0;      // finished frames replaced by a newer one before anyone took them
  uint64_t source_gaps = 0;  // frames missing from the source's sequence (e.g. the driver dropped them)
};

class CaptureThread {
 public:
  struct Options {
    int max_held_frames = 1;        // frames the consumer may hold at once
    // One next() call; longer without a frame is the source's timeout error, which ends the
    // thread. Negative: no limit, but then stop() waits for the source's next frame.
    int source_timeout_ms = 3000;
  };

  // `source` is not owned and must outlive the CaptureThread; start() starts it, stop() stops it.
  explicit CaptureThread(FrameSource& source);
  CaptureThread(FrameSource& source, Options options);
  ~CaptureThread();
  CaptureThread(const CaptureThread&) = delete;
  CaptureThread& operator=(const CaptureThread&) = delete;

  // Allocates the ring, starts the source (errors returned here, nothing left running) and the
  // thread.
  Status start();

  // The newest frame not handed out before, waiting at most timeout_ms (negative: no limit).
  // The frame stays valid until release(frame). At the end: ok with end_of_stream set; a source
  // error is returned as it was reported. Error when max_held_frames are already held, or on
  // timeout.
  Status acquire(CapturedFrame* out, int timeout_ms);
  void release(const CapturedFrame& frame);

  // Joins the thread (it finishes the source's current next() call: about one frame interval,
  // at most source_timeout_ms) and stops the source. Held frames become invalid.
  void stop();

  CaptureStats stats() const;
  const char* describe() const { return source_.describe(); }

 private:
  enum class SlotState { kFree, kFilling, kReady, kHeld };
  struct Slot {
    SlotState state = SlotState::kFree;
    std::vector<uint8_t> pixels;
    CapturedFrame frame;  // frame.image points into pixels
  };

  void run();
  int free_slot_locked() const;

  FrameSource& source_;
  const Options options_;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable frame_ready_;
  std::vector<Slot> slots_;
  int ready_slot_ = -1;     // the newest finished frame, not yet acquired
  int held_count_ = 0;
  bool stop_requested_ = false;
  bool finished_ = false;   // the thread has exited: end of stream or error
  Status source_status_;    // the error that ended the thread, if any
  bool running_ = false;
  bool have_sequence_ = false;
  uint64_t last_sequence_ = 0;
  CaptureStats stats_;
};

}  // namespace xfeat::capture
