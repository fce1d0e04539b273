// Writing a whole file so that readers never see half of it: the bytes go to "<path>.part", which
// is renamed over <path> only after every byte was written and flushed. On failure the temporary
// file is removed and <path> is left as it was.
#pragma once

#include <cstddef>
#include <string>

#include "xfeat/status.h"

namespace xfeat::io {

Status write_file_atomically(const std::string& path, const void* data, size_t size);

}  // namespace xfeat::io
