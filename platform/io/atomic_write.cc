#include "platform/io/atomic_write.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace xfeat::io {

Status write_file_atomically(const std::string& path, const void* data, size_t size) {
  const std::string tmp = path + ".part";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return Status::error("cannot write %s: %s", tmp.c_str(), std::strerror(errno));
  // Keep the first failure's errno: later calls may overwrite it.
  int error = 0;
  if (size != 0 && std::fwrite(data, 1, size, f) != size) error = errno ? errno : EIO;
  if (std::fflush(f) != 0 && error == 0) error = errno;
  if (std::fclose(f) != 0 && error == 0) error = errno;  // close reports deferred write errors
  if (error != 0) {
    std::remove(tmp.c_str());
    return Status::error("cannot write %s: %s", path.c_str(), std::strerror(error));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int rename_errno = errno;
    std::remove(tmp.c_str());
    return Status::error("cannot rename %s to %s: %s", tmp.c_str(), path.c_str(),
                         std::strerror(rename_errno));
  }
  return Status::ok();
}

}  // namespace xfeat::io
