// libcamera:INDEX without a camera. With libcamera support the camera manager starts and finds no
// camera here; without it the error says the build lacks libcamera. Either way: a clear error
// naming the source, and nothing left running. A real camera is checked by hand (README).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "platform/capture/libcamera_source.h"
#include "xfeat/open_frame_source.h"

namespace xfeat::capture {
namespace {

TEST(LibcameraSource, NoCameraIsAClearError) {
  std::unique_ptr<FrameSource> source;
  Status s = open_frame_source("libcamera:0", 480, 360, &source);
  if (!libcamera_support_built()) {
    ASSERT_FALSE(s);
    EXPECT_NE(std::string(s.message()).find("built without libcamera support"), std::string::npos) << s.message();
    return;
  }
  ASSERT_TRUE(s) << s.message();
  s = source->start();
  if (s) GTEST_SKIP() << "a libcamera camera is present: " << source->describe();
  const std::string m = s.message();
  EXPECT_EQ(m.rfind("libcamera:0: ", 0), 0u) << m;
  EXPECT_TRUE(m.find("no libcamera cameras found") != std::string::npos ||
              m.find("camera manager failed to start") != std::string::npos)
      << m;
  source->stop();
  source->stop();  // twice is fine
}

TEST(LibcameraSource, ListingSaysWhatItFound) {
  const std::string text = list_libcamera_cameras();
  EXPECT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
}

}  // namespace
}  // namespace xfeat::capture
