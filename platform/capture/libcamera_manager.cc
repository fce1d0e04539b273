#include "platform/capture/libcamera_manager.h"

#include <condition_variable>
#include <mutex>

namespace xfeat::capture {
namespace {

std::mutex manager_mutex;
std::condition_variable manager_gone;
std::weak_ptr<libcamera::CameraManager> current_manager;
bool manager_alive = false;  // one exists: in use, or stopping after its last user let go

}  // namespace

std::shared_ptr<libcamera::CameraManager> shared_camera_manager() {
  std::unique_lock<std::mutex> lock(manager_mutex);
  if (std::shared_ptr<libcamera::CameraManager> manager = current_manager.lock()) return manager;
  // The last user may still be stopping the previous one: libcamera allows one at a time (and
  // one IPAManager), so a new one waits until it is gone.
  manager_gone.wait(lock, [] { return !manager_alive; });
  if (std::shared_ptr<libcamera::CameraManager> manager = current_manager.lock()) return manager;
  manager_alive = true;
  std::shared_ptr<libcamera::CameraManager> manager(new libcamera::CameraManager, [](libcamera::CameraManager* m) {
    m->stop();
    delete m;
    {
      std::lock_guard<std::mutex> gone(manager_mutex);
      manager_alive = false;
    }
    manager_gone.notify_all();
  });
  if (manager->start() != 0) {
    lock.unlock();  // the deleter takes the lock
    return nullptr;
  }
  current_manager = manager;
  return manager;
}

}  // namespace xfeat::capture
