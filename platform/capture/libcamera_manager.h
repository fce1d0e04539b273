// One libcamera::CameraManager per process: libcamera aborts the program when a second one is
// constructed while the first exists, so every libcamera user here (sources, `xfeat devices`)
// shares this one. The first caller creates and starts it; it stops when the last user lets go.
// Built only with libcamera (platform/capture/CMakeLists.txt).
#pragma once

#include <libcamera/camera_manager.h>

#include <memory>

namespace xfeat::capture {

// The started manager, or nullptr when it fails to start. Thread-safe.
std::shared_ptr<libcamera::CameraManager> shared_camera_manager();

}  // namespace xfeat::capture
