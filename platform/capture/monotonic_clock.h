// CLOCK_MONOTONIC in microseconds: the clock V4L2 stamps buffers with, so frames read from files
// and frames from cameras are timed alike.
#pragma once

#include <cstdint>
#include <ctime>

namespace xfeat::capture {

inline int64_t monotonic_us() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

}  // namespace xfeat::capture
