// Runs a piece of work in a forked child and reports what it cost the child alone: CPU time and
// peak resident memory from wait4's rusage, so the test process's own memory does not count.
// The child first resets its peak-RSS mark (/proc/self/clear_refs "5"): a fork inherits the
// parent's mark, and afterwards ru_maxrss is the child's resident set at the fork (pages shared
// with the test process) plus whatever the work adds.
//
// Under the cross build's emulator (qemu-aarch64 7.2), a forked child never runs: the work is then
// done in the test process itself and only its result is checked (`measured` is false); the
// native run of the same test measures.
//
//   const ChildUsage u = run_in_child([&] { return !read_gray_image(path, &img); });
//   EXPECT_TRUE(u.succeeded);  EXPECT_LT(u.max_rss_bytes, 64 << 20);  EXPECT_LT(u.cpu_ms, 100);
#pragma once

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>

#include "tests/support/emulation.h"

namespace xfeat::testing {

struct ChildUsage {
  bool succeeded = false;  // the work returned true and the child exited normally
  bool measured = false;   // cpu_ms and max_rss_bytes are the child's (not under the emulator)
  double cpu_ms = 0;       // user + system time of the child
  double wall_ms = 0;
  long max_rss_bytes = 0;  // ru_maxrss
};

inline ChildUsage run_in_child(const std::function<bool()>& work) {
  const auto start = std::chrono::steady_clock::now();
  if (running_under_emulator()) {
    ChildUsage usage;
    usage.succeeded = work();
    ::alarm(0);  // a watchdog the work may have set for a child
    usage.wall_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return usage;
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open("/proc/self/clear_refs", O_WRONLY);
    if (fd >= 0) {
      (void)!::write(fd, "5", 1);
      ::close(fd);
    }
    ::_exit(work() ? 0 : 1);
  }
  ChildUsage usage;
  int status = 0;
  struct rusage ru {};
  if (pid < 0 || ::wait4(pid, &status, 0, &ru) != pid) return usage;
  usage.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  usage.succeeded = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  usage.measured = true;
  usage.cpu_ms = (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 +
                 (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-3;
  usage.max_rss_bytes = ru.ru_maxrss * 1024L;
  return usage;
}

// The fail-fast bounds of hostile inputs: 100 ms of CPU and 64 MB of peak RSS (checked when
// ChildUsage::measured).
struct FailFastBound {
  double cpu_ms = 100;
  long max_rss_bytes = 64L << 20;
};

inline FailFastBound fail_fast_bound() { return FailFastBound{}; }

}  // namespace xfeat::testing
