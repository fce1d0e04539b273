// A requested stop (wait_interrupt.h, raised by SIGINT/SIGTERM) ends the sources' waits: a raw
// pipe that has no data and no time limit, and the capture thread's consumer waiting for a frame
// that never comes, both end as end_of_stream once interrupt_waits() is called from another
// thread. Its own binary: the interrupt is process-wide.
#include <gtest/gtest.h>

#include <unistd.h>

#include <memory>
#include <string>
#include <thread>

#include "platform/capture/capture_thread.h"
#include "xfeat/open_frame_source.h"
#include "platform/capture/wait_interrupt.h"
#include "tests/capture/scripted_frame_source.h"

namespace xfeat::capture {
namespace {

using testing::ScriptedFrameSource;

// Raises the interrupt from another thread while `wait` waits (or before: the flag stays up).
template <typename Wait>
Status interrupted_wait(Wait wait) {
  std::thread interrupter([] { interrupt_waits(); });
  const Status s = wait();
  interrupter.join();
  reset_wait_interrupt();
  return s;
}

TEST(WaitInterrupt, EndsARawPipeWaitWithoutALimit) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  std::unique_ptr<FrameSource> source;
  ASSERT_TRUE(open_frame_source("raw:/dev/fd/" + std::to_string(fds[0]) + ":4x2:GREY", 4, 2, &source));
  ASSERT_TRUE(source->start());
  CapturedFrame frame;
  const Status s = interrupted_wait([&] { return source->next(&frame, /*no limit*/ -1); });
  EXPECT_TRUE(s) << s.message();
  EXPECT_TRUE(frame.end_of_stream);
  EXPECT_FALSE(waits_interrupted()) << "reset";
  // Afterwards the source reads on.
  const uint8_t pixels[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  ASSERT_EQ(::write(fds[1], pixels, 8), 8);
  ASSERT_TRUE(source->next(&frame, 1000));
  EXPECT_FALSE(frame.end_of_stream);
  source->stop();
  ::close(fds[0]);
  ::close(fds[1]);
}

TEST(WaitInterrupt, EndsTheCaptureThreadsWaitForAFrame) {
  ScriptedFrameSource source(32, 32, ~0ull);
  source.gated = true;  // no frame until allow(): never, here
  CaptureThread::Options options;
  options.source_timeout_ms = 600000;  // the source itself never gives up here
  CaptureThread capture(source, options);
  ASSERT_TRUE(capture.start());
  CapturedFrame frame;
  const Status s = interrupted_wait([&] { return capture.acquire(&frame, /*no limit*/ -1); });
  EXPECT_TRUE(s) << s.message();
  EXPECT_TRUE(frame.end_of_stream);
  source.finish();
  capture.stop();
}

}  // namespace
}  // namespace xfeat::capture
