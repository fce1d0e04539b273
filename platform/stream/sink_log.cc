#include "platform/stream/sink_log.h"

#include <cstdarg>
#include <cstdio>

namespace xfeat::stream {

void sink_log(const SinkOptions& options, const char* format, ...) {
  char line[320];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  if (options.log != nullptr) {
    options.log(options.log_context, line);
  } else {
    std::fprintf(stderr, "xfeat stream: %s\n", line);
  }
}

}  // namespace xfeat::stream
