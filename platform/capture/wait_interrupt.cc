#include "platform/capture/wait_interrupt.h"

#include <sys/eventfd.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>

namespace xfeat::capture {
namespace {

std::atomic<bool> interrupted{false};
std::atomic<int> event_fd{-1};

}  // namespace

int wait_interrupt_fd() {
  // A function-local static: created once, thread-safely, outside any signal handler.
  static const int fd = [] {
    const int created = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    event_fd.store(created);
    return created;
  }();
  return fd;
}

void interrupt_waits() {
  interrupted.store(true);
  const int fd = event_fd.load();
  if (fd >= 0) {
    const uint64_t one = 1;
    if (::write(fd, &one, sizeof one) < 0) {
      // EAGAIN: already readable
    }
  }
}

bool waits_interrupted() { return interrupted.load(); }

void reset_wait_interrupt() {
  interrupted.store(false);
  const int fd = wait_interrupt_fd();
  uint64_t count;
  if (fd >= 0 && ::read(fd, &count, sizeof count) < 0) {
    // EAGAIN: was not readable
  }
}

}  // namespace xfeat::capture
