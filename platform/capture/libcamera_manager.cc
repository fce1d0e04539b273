#include "platform/capture/libcamera_manager.h"

#include <mutex>

namespace xfeat::capture {

std::shared_ptr<libcamera::CameraManager> shared_camera_manager() {
  static std::mutex mutex;
  static std::weak_ptr<libcamera::CameraManager> current;
  std::lock_guard<std::mutex> lock(mutex);
  if (std::shared_ptr<libcamera::CameraManager> manager = current.lock()) return manager;
  // A new one only once the last user has dropped the previous one (its deleter has run).
  auto manager =
      std::shared_ptr<libcamera::CameraManager>(new libcamera::CameraManager, [](libcamera::CameraManager* m) {
        m->stop();
        delete m;
      });
  if (manager->start() != 0) return nullptr;
  current = manager;
  return manager;
}

}  // namespace xfeat::capture
