#include "platform/stream/fd_sink.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

namespace xfeat::stream {
namespace {

void ignore_sigpipe_if_default() {
  struct sigaction current;
  if (sigaction(SIGPIPE, nullptr, &current) == 0 && current.sa_handler == SIG_DFL) {
    signal(SIGPIPE, SIG_IGN);
  }
}

}  // namespace

Status FdSink::open_stdout(std::unique_ptr<MatchSink>* out) {
  ignore_sigpipe_if_default();
  out->reset(new FdSink(STDOUT_FILENO, /*owns_fd=*/false, "-"));
  return Status::ok();
}

Status FdSink::open_file(const std::string& uri, const std::string& path,
                         std::unique_ptr<MatchSink>* out) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return Status::error("match sink '%s': cannot open %s for writing: %s", uri.c_str(),
                         path.c_str(), std::strerror(errno));
  }
  ignore_sigpipe_if_default();  // the path may be a named pipe
  out->reset(new FdSink(fd, /*owns_fd=*/true, uri));
  return Status::ok();
}

FdSink::FdSink(int fd, bool owns_fd, std::string uri)
    : fd_(fd), owns_fd_(owns_fd), uri_(std::move(uri)) {
  stats_.client_count = 1;
  stats_.clients_accepted = 1;
  stats_.clients[0].id = 1;
  std::snprintf(stats_.clients[0].peer, sizeof stats_.clients[0].peer, "%s",
                fd == STDOUT_FILENO && !owns_fd ? "stdout" : uri_.c_str());
}

FdSink::~FdSink() { close(); }

Status FdSink::write(const uint8_t* bytes, size_t n) {
  if (fd_ < 0) return Status::error("match sink '%s': write after close", uri_.c_str());
  size_t done = 0;
  while (done < n) {
    const ssize_t r = ::write(fd_, bytes + done, n - done);
    if (r > 0) {
      done += static_cast<size_t>(r);
      continue;
    }
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      // Someone made the descriptor non-blocking (a shared stdout): wait for room instead.
      pollfd p = {fd_, POLLOUT, 0};
      ::poll(&p, 1, -1);
      continue;
    }
    const int error = r < 0 ? errno : EIO;
    ++stats_.frames_dropped;
    ++stats_.clients[0].frames_dropped;
    return Status::error("match sink '%s': write failed after %zu of %zu bytes: %s",
                         uri_.c_str(), done, n, std::strerror(error));
  }
  ++stats_.frames_written;
  ++stats_.frames_sent;
  ++stats_.clients[0].frames_sent;
  return Status::ok();
}

SinkStats FdSink::stats() const { return stats_; }

Status FdSink::close() {
  if (fd_ < 0) return Status::ok();
  const int fd = fd_;
  fd_ = -1;
  stats_.client_count = 0;
  // close() reports errors deferred by the file system (NFS, quota).
  if (owns_fd_ && ::close(fd) != 0) {
    return Status::error("match sink '%s': close failed: %s", uri_.c_str(), std::strerror(errno));
  }
  return Status::ok();
}

}  // namespace xfeat::stream
