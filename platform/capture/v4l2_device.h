// The seam between the V4L2 code and the kernel: the handful of system calls V4L2 capture makes,
// with the system calls' own contract (-1 and errno on failure). LinuxV4l2Device passes them
// straight through; tests substitute a scripted device, so negotiation, buffer cycling and every
// error path run without a camera.
#pragma once

#include <poll.h>
#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

#include "xfeat/status.h"

namespace xfeat::capture {

class V4l2Device {
 public:
  virtual ~V4l2Device() = default;

  virtual int open(const char* path, int flags) = 0;
  virtual int close(int fd) = 0;
  virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
  virtual void* mmap(size_t length, int prot, int flags, int fd, off_t offset) = 0;  // MAP_FAILED on error
  virtual int munmap(void* address, size_t length) = 0;
  virtual int poll(pollfd* fds, nfds_t count, int timeout_ms) = 0;

  // The V4L2 video nodes present (/dev/videoN), ordered by N. An empty list is not an error.
  virtual Status list_video_nodes(std::vector<std::string>* paths) = 0;
};

// The real kernel. One shared, stateless instance.
V4l2Device& linux_v4l2_device();

// ioctl() retried while it fails with EINTR (a signal arrived), as every V4L2 client must.
int v4l2_ioctl(V4l2Device& device, int fd, unsigned long request, void* arg);

}  // namespace xfeat::capture
