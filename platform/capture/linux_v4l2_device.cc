// V4l2Device backed by the real system calls.
#include <dirent.h>
#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "platform/capture/v4l2_device.h"

namespace xfeat::capture {
namespace {

constexpr char kDevDir[] = "/dev";
constexpr char kVideoPrefix[] = "video";

// N of "videoN", or -1 when the name is not a video node.
int video_node_index(const char* name) {
  const size_t prefix = sizeof kVideoPrefix - 1;
  if (std::strncmp(name, kVideoPrefix, prefix) != 0 || name[prefix] == '\0') return -1;
  char* end = nullptr;
  const long n = std::strtol(name + prefix, &end, 10);
  return (*end == '\0' && n >= 0) ? static_cast<int>(n) : -1;
}

class LinuxV4l2Device final : public V4l2Device {
 public:
  int open(const char* path, int flags) override { return ::open(path, flags); }
  int close(int fd) override { return ::close(fd); }
  int ioctl(int fd, unsigned long request, void* arg) override { return ::ioctl(fd, request, arg); }
  void* mmap(size_t length, int prot, int flags, int fd, off_t offset) override {
    return ::mmap(nullptr, length, prot, flags, fd, offset);
  }
  int munmap(void* address, size_t length) override { return ::munmap(address, length); }
  int poll(pollfd* fds, nfds_t count, int timeout_ms) override { return ::poll(fds, count, timeout_ms); }

  Status list_video_nodes(std::vector<std::string>* paths) override {
    paths->clear();
    DIR* dir = ::opendir(kDevDir);
    if (!dir) return Status::error("cannot list %s: %s", kDevDir, std::strerror(errno));
    std::vector<std::pair<int, std::string>> found;
    while (const dirent* entry = ::readdir(dir)) {
      const int n = video_node_index(entry->d_name);
      if (n >= 0) found.emplace_back(n, std::string(kDevDir) + "/" + entry->d_name);
    }
    ::closedir(dir);
    std::sort(found.begin(), found.end());
    for (auto& f : found) paths->push_back(std::move(f.second));
    return Status::ok();
  }
};

}  // namespace

V4l2Device& linux_v4l2_device() {
  static LinuxV4l2Device device;
  return device;
}

int v4l2_ioctl(V4l2Device& device, int fd, unsigned long request, void* arg) {
  int r;
  do {
    r = device.ioctl(fd, request, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}

}  // namespace xfeat::capture
