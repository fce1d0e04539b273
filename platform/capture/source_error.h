// Errors from a frame source start with the source's name ("v4l2:/dev/video0: ..."), so a message
// on its own says which camera or file failed.
#pragma once

#include <cstdarg>
#include <cstdio>

#include "xfeat/status.h"

namespace xfeat::capture {

inline Status source_error(const char* source, const char* format, ...) __attribute__((format(printf, 2, 3)));

inline Status source_error(const char* source, const char* format, ...) {
  char reason[200];
  va_list args;
  va_start(args, format);
  std::vsnprintf(reason, sizeof reason, format, args);
  va_end(args);
  return Status::error("%s: %s", source, reason);
}

}  // namespace xfeat::capture
