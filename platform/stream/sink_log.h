// One log line from a sink, formatted on the stack (no allocation) and handed to the options'
// callback, or to stderr when there is none.
#pragma once

#include "xfeat/sink_options.h"

namespace xfeat::stream {

void sink_log(const SinkOptions& options, const char* format, ...)
    __attribute__((format(printf, 2, 3)));

}  // namespace xfeat::stream
