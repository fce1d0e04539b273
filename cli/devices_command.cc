// `xfeat devices`: the cameras this machine offers, with their formats and sizes.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command_line.h"
#include "cli/commands.h"
#include "platform/capture/libcamera_source.h"
#include "platform/capture/v4l2_device_list.h"

namespace xfeat::cli {

int devices_command(int argc, char** argv) {
  CommandLine cl;
  Status s = cl.parse(argc, argv, {{"--help", false}});
  if (s && cl.has("--help")) {
    std::fputs("usage: xfeat devices\n\nLists V4L2 capture devices (/dev/video*) with their pixel formats and frame\n"
               "sizes, and libcamera cameras when built with libcamera. Use one with\n"
               "`xfeat track --source v4l2:/dev/videoN` or `--source libcamera:INDEX`.\n",
               stdout);
    return 0;
  }
  if (s && !cl.positionals().empty()) s = Status::error("devices takes no arguments (see --help)");
  if (!s) return fail("devices", s);

  std::vector<capture::V4l2DeviceInfo> devices;
  s = capture::list_v4l2_devices(capture::linux_v4l2_device(), &devices);
  if (!s) return fail("devices", s);
  std::fputs(capture::format_v4l2_device_list(devices).c_str(), stdout);
  if (capture::libcamera_support_built()) std::fputs(capture::list_libcamera_cameras().c_str(), stdout);
  return 0;
}

}  // namespace xfeat::cli
