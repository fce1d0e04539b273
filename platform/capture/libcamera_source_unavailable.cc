// libcamera_source.h for builds without libcamera (not found, or XFEAT_LIBCAMERA=OFF).
#include "platform/capture/libcamera_source.h"

namespace xfeat::capture {

bool libcamera_support_built() { return false; }

Status open_libcamera_source(int index, int, int, FitMode, int, std::unique_ptr<FrameSource>*) {
  return Status::error(
      "libcamera:%d: this xfeat was built without libcamera support (install libcamera-dev and "
      "reconfigure with -DXFEAT_LIBCAMERA=ON), or use a v4l2: source",
      index);
}

std::string list_libcamera_cameras() { return "libcamera: built without libcamera support\n"; }

}  // namespace xfeat::capture
