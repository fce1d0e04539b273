// `xfeat devices` listing and the default camera, on fake kernels.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "platform/capture/v4l2_device_list.h"
#include "tests/capture/fake_v4l2_device.h"

namespace xfeat::capture {
namespace {

using testing::FakeV4l2Device;
using testing::FakeV4l2Node;

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(V4l2DeviceList, NoDevices) {
  FakeV4l2Device device;
  std::vector<V4l2DeviceInfo> devices;
  ASSERT_TRUE(list_v4l2_devices(device, &devices));
  EXPECT_TRUE(devices.empty());
  EXPECT_EQ(format_v4l2_device_list(devices), "no V4L2 capture devices found\n");
  std::string path;
  EXPECT_FALSE(find_default_camera(device, &path));
}

TEST(V4l2DeviceList, WebcamWithMetadataNodeAndCodec) {
  FakeV4l2Device device;
  FakeV4l2Node& cam = device.add_node("/dev/video0");
  cam.card = "HD Pro Webcam C920";
  cam.driver = "uvcvideo";
  cam.bus_info = "usb-3f980000.usb-1.3";
  cam.formats = {{V4L2_PIX_FMT_YUYV, "YUYV 4:2:2", {{640, 480}, {1280, 720}}},
                 {V4L2_PIX_FMT_MJPEG, "Motion-JPEG", {{1920, 1080}}}};
  FakeV4l2Node& meta = device.add_node("/dev/video1");
  meta.card = "HD Pro Webcam C920";
  meta.driver = "uvcvideo";
  meta.caps = V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING;
  FakeV4l2Node& codec = device.add_node("/dev/video10");
  codec.card = "bcm2835-codec-decode";
  codec.driver = "bcm2835-codec";
  codec.caps = V4L2_CAP_VIDEO_M2M_MPLANE | V4L2_CAP_STREAMING;
  device.add_node("/dev/video11").open_errno = EACCES;

  std::vector<V4l2DeviceInfo> devices;
  ASSERT_TRUE(list_v4l2_devices(device, &devices));
  ASSERT_EQ(devices.size(), 4u);
  EXPECT_TRUE(devices[0].capture);
  EXPECT_FALSE(devices[1].capture);
  EXPECT_FALSE(devices[2].capture);
  ASSERT_EQ(devices[0].formats.size(), 2u);
  ASSERT_EQ(devices[0].formats[0].sizes.size(), 2u);

  const std::string text = format_v4l2_device_list(devices);
  EXPECT_TRUE(has(text, "/dev/video0: HD Pro Webcam C920\n")) << text;
  EXPECT_TRUE(has(text, "driver: uvcvideo, bus: usb-3f980000.usb-1.3")) << text;
  EXPECT_TRUE(has(text, "capabilities: video-capture streaming")) << text;
  EXPECT_TRUE(has(text, "YUYV (YUYV 4:2:2): 640x480 1280x720   <- used by v4l2:/dev/video0")) << text;
  EXPECT_TRUE(has(text, "MJPG (Motion-JPEG): 1920x1080\n")) << text;
  EXPECT_TRUE(has(text, "other video nodes")) << text;
  EXPECT_TRUE(has(text, "/dev/video1: HD Pro Webcam C920 (uvcvideo; metadata-capture streaming)")) << text;
  EXPECT_TRUE(has(text, "/dev/video10: bcm2835-codec-decode")) << text;
  EXPECT_TRUE(has(text, "/dev/video11: cannot open: Permission denied")) << text;
  EXPECT_FALSE(has(text, "no V4L2 capture devices found")) << text;
  EXPECT_EQ(device.open_fds(), 0);  // listing closes what it opens

  std::string path;
  ASSERT_TRUE(find_default_camera(device, &path));
  EXPECT_EQ(path, "/dev/video0");
}

TEST(V4l2DeviceList, OnlyNonCaptureNodes) {
  FakeV4l2Device device;
  device.add_node("/dev/video10").caps = V4L2_CAP_VIDEO_M2M_MPLANE | V4L2_CAP_STREAMING;
  std::vector<V4l2DeviceInfo> devices;
  ASSERT_TRUE(list_v4l2_devices(device, &devices));
  const std::string text = format_v4l2_device_list(devices);
  EXPECT_TRUE(has(text, "no V4L2 capture devices found\n")) << text;
  EXPECT_TRUE(has(text, "/dev/video10")) << text;
  std::string path;
  EXPECT_FALSE(find_default_camera(device, &path));
}

TEST(V4l2DeviceList, DefaultCameraPrefersAConvertibleOne) {
  FakeV4l2Device device;
  device.add_node("/dev/video0").formats = {{V4L2_PIX_FMT_MJPEG, "Motion-JPEG", {{640, 480}}}};
  device.add_node("/dev/video2").formats = {{V4L2_PIX_FMT_UYVY, "UYVY 4:2:2", {{640, 480}}}};
  std::string path;
  ASSERT_TRUE(find_default_camera(device, &path));
  EXPECT_EQ(path, "/dev/video2");

  std::vector<V4l2DeviceInfo> devices;
  ASSERT_TRUE(list_v4l2_devices(device, &devices));
  const std::string text = format_v4l2_device_list(devices);
  EXPECT_TRUE(has(text, "xfeat cannot use this device")) << text;
}

TEST(V4l2DeviceList, DefaultCameraFallsBackToAnyCaptureNode) {
  FakeV4l2Device device;
  device.add_node("/dev/video0").formats = {{V4L2_PIX_FMT_MJPEG, "Motion-JPEG", {{640, 480}}}};
  std::string path;
  ASSERT_TRUE(find_default_camera(device, &path));
  EXPECT_EQ(path, "/dev/video0");
}

TEST(V4l2DeviceListOnLinux, ListsWithoutFailing) {
  std::vector<V4l2DeviceInfo> devices;
  ASSERT_TRUE(list_v4l2_devices(linux_v4l2_device(), &devices));
  const std::string text = format_v4l2_device_list(devices);
  EXPECT_FALSE(text.empty());
  if (devices.empty()) {
    EXPECT_EQ(text, "no V4L2 capture devices found\n");
  }
}

}  // namespace
}  // namespace xfeat::capture
