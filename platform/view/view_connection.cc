#include "platform/view/view_connection.h"

#include <sys/socket.h>
#include <sys/uio.h>

#include <cerrno>

namespace xfeat::view {
namespace {

bool would_block(int error) { return error == EAGAIN || error == EWOULDBLOCK || error == EINTR; }

}  // namespace

void Connection::send_later(const void* first, size_t first_size, const void* second, size_t second_size) {
  out[0] = static_cast<const uint8_t*>(first);
  out_size[0] = first_size;
  out[1] = static_cast<const uint8_t*>(second);
  out_size[1] = second_size;
  out_sent = 0;
}

IoResult send_pending(Connection& c, int64_t now_ms) {
  while (c.pending()) {
    iovec pieces[2];
    int count = 0;
    size_t skip = c.out_sent;
    for (int i = 0; i < 2; ++i) {
      if (skip >= c.out_size[i]) {
        skip -= c.out_size[i];
        continue;
      }
      pieces[count].iov_base = const_cast<uint8_t*>(c.out[i] + skip);
      pieces[count].iov_len = c.out_size[i] - skip;
      ++count;
      skip = 0;
    }
    msghdr message = {};
    message.msg_iov = pieces;
    message.msg_iovlen = static_cast<size_t>(count);
    const ssize_t n = ::sendmsg(c.fd, &message, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) return would_block(errno) ? IoResult::kOk : IoResult::kClosed;
    c.out_sent += static_cast<size_t>(n);
    c.last_progress_ms = now_ms;
  }
  return IoResult::kOk;
}

IoResult read_request_bytes(Connection& c) {
  while (c.request_size < sizeof c.request) {
    const ssize_t n = ::recv(c.fd, c.request + c.request_size, sizeof c.request - c.request_size, MSG_DONTWAIT);
    if (n == 0) return IoResult::kClosed;
    if (n < 0) return would_block(errno) ? IoResult::kOk : IoResult::kClosed;
    c.request_size += static_cast<size_t>(n);
  }
  return IoResult::kOk;
}

IoResult discard_input(Connection& c, size_t limit) {
  char scratch[4096];
  while (c.drained < limit) {
    const ssize_t n = ::recv(c.fd, scratch, sizeof scratch, MSG_DONTWAIT);
    if (n == 0) return IoResult::kClosed;
    if (n < 0) return would_block(errno) ? IoResult::kOk : IoResult::kClosed;
    c.drained += static_cast<size_t>(n);
  }
  return IoResult::kClosed;  // over the limit: stop listening
}

}  // namespace xfeat::view
