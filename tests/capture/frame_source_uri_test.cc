// The --source grammar.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "platform/capture/frame_source_uri.h"
#include "xfeat/open_frame_source.h"

namespace xfeat::capture {
namespace {

bool contains(const Status& s, const char* text) { return std::string(s.message()).find(text) != std::string::npos; }

TEST(FrameSourceUri, Images) {
  FrameSourceUri u;
  ASSERT_TRUE(parse_frame_source_uri("images:/data/tum", &u));
  EXPECT_EQ(u.kind, SourceKind::kImages);
  EXPECT_EQ(u.path, "/data/tum");
  EXPECT_FALSE(parse_frame_source_uri("images:", &u));
}

TEST(FrameSourceUri, Raw) {
  FrameSourceUri u;
  ASSERT_TRUE(parse_frame_source_uri("raw:-:640x480:YUYV", &u));
  EXPECT_EQ(u.kind, SourceKind::kRaw);
  EXPECT_EQ(u.path, "-");
  EXPECT_EQ(u.width, 640);
  EXPECT_EQ(u.height, 480);
  EXPECT_EQ(u.format, PixelFormat::kYuyv);
  ASSERT_TRUE(parse_frame_source_uri("raw:/tmp/a:b.raw:320x240:nv12", &u));  // ':' inside the name
  EXPECT_EQ(u.path, "/tmp/a:b.raw");
  EXPECT_EQ(u.format, PixelFormat::kNv12);
  Status s = parse_frame_source_uri("raw:/tmp/x.raw:640x480:MJPG", &u);
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "MJPG")) << s.message();
  EXPECT_FALSE(parse_frame_source_uri("raw:/tmp/x.raw:640:GREY", &u));
  EXPECT_FALSE(parse_frame_source_uri("raw:/tmp/x.raw", &u));
  EXPECT_FALSE(parse_frame_source_uri("raw::640x480:GREY", &u));
}

TEST(FrameSourceUri, V4l2WithAndWithoutMode) {
  FrameSourceUri u;
  ASSERT_TRUE(parse_frame_source_uri("v4l2:/dev/video0", &u));
  EXPECT_EQ(u.kind, SourceKind::kV4l2);
  EXPECT_EQ(u.path, "/dev/video0");
  EXPECT_EQ(u.width, 0);
  EXPECT_EQ(u.fps, 0);
  ASSERT_TRUE(parse_frame_source_uri("v4l2:/dev/video2:1280x720", &u));
  EXPECT_EQ(u.path, "/dev/video2");
  EXPECT_EQ(u.width, 1280);
  EXPECT_EQ(u.height, 720);
  EXPECT_EQ(u.fps, 0);
  ASSERT_TRUE(parse_frame_source_uri("v4l2:/dev/video1:640x480@15", &u));
  EXPECT_EQ(u.path, "/dev/video1");
  EXPECT_EQ(u.fps, 15);
  EXPECT_FALSE(parse_frame_source_uri("v4l2:", &u));
  EXPECT_FALSE(parse_frame_source_uri("v4l2::640x480", &u));
}

TEST(FrameSourceUri, V4l2StablePathsMayContainColons) {
  FrameSourceUri u;
  const std::string by_path = "/dev/v4l/by-path/platform-5200000.usb-usb-0:1:1.0-video-index0";
  ASSERT_TRUE(parse_frame_source_uri("v4l2:" + by_path, &u));
  EXPECT_EQ(u.path, by_path);
  EXPECT_EQ(u.width, 0);
  ASSERT_TRUE(parse_frame_source_uri("v4l2:" + by_path + ":640x480@30", &u));
  EXPECT_EQ(u.path, by_path);
  EXPECT_EQ(u.width, 640);
  EXPECT_EQ(u.fps, 30);
  // Not a mode: part of the path, so start() will say it cannot open "/dev/video0:640x480@".
  ASSERT_TRUE(parse_frame_source_uri("v4l2:/dev/video0:640x480@", &u));
  EXPECT_EQ(u.path, "/dev/video0:640x480@");
}

TEST(FrameSourceUri, Libcamera) {
  FrameSourceUri u;
  ASSERT_TRUE(parse_frame_source_uri("libcamera", &u));
  EXPECT_EQ(u.kind, SourceKind::kLibcamera);
  EXPECT_EQ(u.camera_index, 0);
  ASSERT_TRUE(parse_frame_source_uri("libcamera:1", &u));
  EXPECT_EQ(u.camera_index, 1);
  EXPECT_FALSE(parse_frame_source_uri("libcamera:front", &u));
}

TEST(FrameSourceUri, UnknownKindShowsTheGrammar) {
  FrameSourceUri u;
  Status s = parse_frame_source_uri("/dev/video0", &u);
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "'/dev/video0'")) << s.message();
  EXPECT_TRUE(contains(s, "v4l2:/dev/videoN")) << s.message();
}

TEST(OpenFrameSource, MakesUnstartedSourcesThatDescribeThemselves) {
  std::unique_ptr<FrameSource> source;
  ASSERT_TRUE(open_frame_source("images:/nonexistent", 480, 360, &source));
  EXPECT_STREQ(source->describe(), "images:/nonexistent");
  EXPECT_EQ(source->frame_width(), 480);
  ASSERT_TRUE(open_frame_source("v4l2:/dev/video9:640x480@30", 480, 360, &source));
  EXPECT_STREQ(source->describe(), "v4l2:/dev/video9");
  EXPECT_FALSE(open_frame_source("v4l2:/dev/video0", 0, 360, &source));
  EXPECT_FALSE(open_frame_source("webcam", 480, 360, &source));
}

}  // namespace
}  // namespace xfeat::capture
