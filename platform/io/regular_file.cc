#include "platform/io/regular_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace xfeat::io {
namespace {

class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

const char* file_kind_name(unsigned mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

Status read_regular_file(const std::string& path, size_t max_bytes, std::vector<uint8_t>* bytes) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever. It has no
  // effect on regular files, the only kind read below.
  const FileDescriptor file(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (file.get() < 0)
    return Status::error("cannot open %s: %s", path.c_str(), std::strerror(errno));
  struct stat st;
  if (::fstat(file.get(), &st) != 0)
    return Status::error("cannot stat %s: %s", path.c_str(), std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    return Status::error("%s is %s, not a regular file", path.c_str(), file_kind_name(st.st_mode));
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  if (size > max_bytes)
    return Status::error("%s: file too large (%llu bytes, the limit is %zu)", path.c_str(),
                         static_cast<unsigned long long>(size), max_bytes);
  bytes->resize(static_cast<size_t>(size));
  size_t done = 0;
  while (done < bytes->size()) {
    const ssize_t got = ::read(file.get(), bytes->data() + done, bytes->size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) return Status::error("cannot read %s: %s", path.c_str(), std::strerror(errno));
    if (got == 0) break;  // the file shrank while being read: keep what it holds now
    done += static_cast<size_t>(got);
  }
  bytes->resize(done);
  return Status::ok();
}

}  // namespace xfeat::io
