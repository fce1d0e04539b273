// Reading a file that may be hostile: only regular files are opened (a FIFO, a device such as
// /dev/zero, or a directory named like an image is refused at once, never waited on), and only up
// to a size limit, checked before anything is read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "xfeat/status.h"

namespace xfeat::io {

// The whole of `path` into *bytes. Errors name the path and the reason: cannot open, not a
// regular file (and what it is), larger than max_bytes, read error.
Status read_regular_file(const std::string& path, size_t max_bytes, std::vector<uint8_t>* bytes);

// "a directory", "a FIFO", "a character device", ... for a stat() st_mode, for messages.
const char* file_kind_name(unsigned mode);

}  // namespace xfeat::io
