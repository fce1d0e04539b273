#include "platform/stream/tcp_sink.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>

#include "platform/stream/listen_socket.h"
#include "platform/stream/sink_log.h"

namespace xfeat::stream {
namespace {

constexpr int kListenBacklog = 8;
// Bounds the time one write() spends on a flood of connection attempts.
constexpr int kMaxAcceptsPerWrite = 8;
// Never blocks, never raises SIGPIPE: a gone client shows up as EPIPE/ECONNRESET.
constexpr int kSendFlags = MSG_NOSIGNAL | MSG_DONTWAIT;

int64_t monotonic_ms() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000 + ts.tv_nsec / 1000000;
}

bool would_block(int error) { return error == EAGAIN || error == EWOULDBLOCK; }

}  // namespace

TcpSink::TcpSink(const std::string& uri, const SinkOptions& options)
    : uri_(uri), bound_uri_(uri), options_(options) {}

TcpSink::~TcpSink() { close(); }

Status TcpSink::open(const std::string& uri, const std::string& host, int port,
                     const SinkOptions& options, std::unique_ptr<TcpSink>* out) {
  if (port < 0 || port > 65535) {
    return Status::error("match sink '%s': port %d is outside 0..65535", uri.c_str(), port);
  }
  if (options.max_clients < 1 || options.max_clients > kMaxSinkClients) {
    return Status::error("match sink '%s': max_clients %d is outside 1..%d", uri.c_str(),
                         options.max_clients, kMaxSinkClients);
  }
  if (options.queue_bytes == 0 ||
      options.queue_bytes > SIZE_MAX / static_cast<size_t>(options.max_clients)) {
    return Status::error("match sink '%s': queue_bytes %zu is out of range", uri.c_str(),
                         options.queue_bytes);
  }

  stream::ListenSocket listening;
  const std::string what = "match sink '" + uri + "'";
  Status s = listen_on(host, port, kListenBacklog, what.c_str(), "tcp", &listening);
  if (!s) return s;
  std::unique_ptr<TcpSink> sink(new TcpSink(uri, options));
  sink->listen_fd_ = listening.fd;
  sink->port_ = listening.port;
  sink->bound_uri_ = listening.url;

  // Every queue exists from the start, so a client connecting later costs no allocation.
  const size_t clients = static_cast<size_t>(options.max_clients);
  sink->queue_storage_.reset(new (std::nothrow) uint8_t[clients * options.queue_bytes]);
  sink->clients_.reset(new (std::nothrow) Client[clients]);
  if (!sink->queue_storage_ || !sink->clients_) {
    return Status::error("match sink '%s': cannot allocate %d client queues of %zu bytes",
                         uri.c_str(), options.max_clients, options.queue_bytes);
  }
  for (size_t i = 0; i < clients; ++i) {
    sink->clients_[i].queue =
        ByteRing(sink->queue_storage_.get() + i * options.queue_bytes, options.queue_bytes);
  }
  sink_log(options, "%s: listening", sink->bound_uri_.c_str());
  *out = std::move(sink);
  return Status::ok();
}

void TcpSink::accept_pending() {
  for (int attempt = 0; attempt < kMaxAcceptsPerWrite; ++attempt) {
    sockaddr_storage addr = {};
    socklen_t addr_size = sizeof addr;
    const int fd = accept4(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &addr_size,
                           SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      if (!would_block(errno)) {
        sink_log(options_, "%s: accept failed: %s", bound_uri_.c_str(), std::strerror(errno));
      }
      return;
    }
    char peer[64];
    format_socket_address(addr, peer, sizeof peer);

    Client* slot = nullptr;
    for (int i = 0; i < options_.max_clients && slot == nullptr; ++i) {
      if (clients_[i].fd < 0) slot = &clients_[i];
    }
    if (slot == nullptr) {
      ::close(fd);
      ++totals_.clients_rejected;
      sink_log(options_, "%s: refused %s: all %d client slots are busy", bound_uri_.c_str(), peer,
               options_.max_clients);
      continue;
    }
    const int one = 1;
    // Each frame is one send: push it out now rather than wait to coalesce (live tracking).
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    if (options_.socket_send_buffer_bytes > 0) {
      setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &options_.socket_send_buffer_bytes,
                 sizeof options_.socket_send_buffer_bytes);
    }
    slot->fd = fd;
    slot->id = next_client_id_++;
    std::memcpy(slot->peer, peer, sizeof slot->peer);
    slot->queue.clear();
    slot->frames_sent = 0;
    slot->frames_dropped = 0;
    ++totals_.clients_accepted;
    sink_log(options_, "%s: client %d (%s) connected", bound_uri_.c_str(), slot->id, slot->peer);
  }
}

bool TcpSink::flush_client(Client& client) {
  while (!client.queue.empty()) {
    const ByteRing::Pieces pieces = client.queue.pieces();
    iovec parts[2] = {{const_cast<uint8_t*>(pieces.first), pieces.first_size},
                      {const_cast<uint8_t*>(pieces.second), pieces.second_size}};
    msghdr message = {};
    message.msg_iov = parts;
    message.msg_iovlen = pieces.second_size != 0 ? 2 : 1;
    const ssize_t sent = ::sendmsg(client.fd, &message, kSendFlags);
    if (sent > 0) {
      client.queue.consume(static_cast<size_t>(sent));
      continue;
    }
    if (sent < 0 && errno == EINTR) continue;
    if (sent < 0 && would_block(errno)) return true;
    disconnect(client, sent < 0 ? errno : EPIPE);
    return false;
  }
  return true;
}

void TcpSink::send_frame(Client& client, const uint8_t* bytes, size_t n) {
  // Whole frames only: admit it when the queue could hold all of it, even if the socket then
  // takes most of it directly. Otherwise a partial send could leave half a frame behind.
  if (client.queue.free_space() < n) {
    ++client.frames_dropped;
    ++totals_.frames_dropped;
    if (n > client.queue.capacity() && !warned_oversized_frame_) {
      warned_oversized_frame_ = true;
      sink_log(options_, "%s: a frame of %zu bytes exceeds the client queue (%zu bytes); raise "
               "queue_bytes", bound_uri_.c_str(), n, client.queue.capacity());
    }
    return;
  }
  size_t done = 0;
  if (client.queue.empty()) {
    while (done < n) {
      const ssize_t sent = ::send(client.fd, bytes + done, n - done, kSendFlags);
      if (sent > 0) {
        done += static_cast<size_t>(sent);
        continue;
      }
      if (sent < 0 && errno == EINTR) continue;
      if (sent < 0 && would_block(errno)) break;
      disconnect(client, sent < 0 ? errno : EPIPE);
      return;
    }
  }
  client.queue.push(bytes + done, n - done);  // fits: checked above
  ++client.frames_sent;
  ++totals_.frames_sent;
}

void TcpSink::disconnect(Client& client, int error) {
  sink_log(options_, "%s: client %d (%s) disconnected (%s) after %llu frames sent, %llu dropped",
           bound_uri_.c_str(), client.id, client.peer, std::strerror(error),
           static_cast<unsigned long long>(client.frames_sent),
           static_cast<unsigned long long>(client.frames_dropped));
  ::close(client.fd);
  client.fd = -1;
  client.queue.clear();
  ++totals_.clients_disconnected;
}

Status TcpSink::write(const uint8_t* bytes, size_t n) {
  if (listen_fd_ < 0) return Status::error("match sink '%s': write after close", uri_.c_str());
  accept_pending();
  for (int i = 0; i < options_.max_clients; ++i) {
    Client& client = clients_[i];
    if (client.fd >= 0 && flush_client(client)) send_frame(client, bytes, n);
  }
  ++totals_.frames_written;
  return Status::ok();
}

Status TcpSink::flush() {
  if (listen_fd_ < 0) return Status::error("match sink '%s': flush after close", uri_.c_str());
  accept_pending();
  for (int i = 0; i < options_.max_clients; ++i) {
    if (clients_[i].fd >= 0) flush_client(clients_[i]);
  }
  return Status::ok();
}

SinkStats TcpSink::stats() const {
  SinkStats s = totals_;
  s.client_count = 0;
  if (!clients_) return s;
  for (int i = 0; i < options_.max_clients; ++i) {
    const Client& client = clients_[i];
    if (client.fd < 0) continue;
    SinkClientStats& c = s.clients[s.client_count++];
    c.id = client.id;
    std::memcpy(c.peer, client.peer, sizeof c.peer);
    c.frames_sent = client.frames_sent;
    c.frames_dropped = client.frames_dropped;
    c.queued_bytes = client.queue.size();
  }
  return s;
}

Status TcpSink::close() {
  if (listen_fd_ < 0) return Status::ok();
  ::close(listen_fd_);
  listen_fd_ = -1;
  if (!clients_) return Status::ok();

  // Give clients that are still reading a bounded chance to receive what is queued.
  const int linger_ms = options_.close_linger_ms > 0 ? options_.close_linger_ms : 0;
  const int64_t deadline = monotonic_ms() + linger_ms;
  for (;;) {
    pollfd waiting[kMaxSinkClients];
    Client* owners[kMaxSinkClients];
    nfds_t count = 0;
    for (int i = 0; i < options_.max_clients; ++i) {
      if (clients_[i].fd >= 0 && !clients_[i].queue.empty()) {
        waiting[count] = {clients_[i].fd, POLLOUT, 0};
        owners[count++] = &clients_[i];
      }
    }
    const int64_t left = deadline - monotonic_ms();
    if (count == 0 || left <= 0) break;
    if (::poll(waiting, count, static_cast<int>(left)) < 0 && errno != EINTR) break;
    for (nfds_t i = 0; i < count; ++i) {
      if (waiting[i].revents != 0) flush_client(*owners[i]);
    }
  }
  for (int i = 0; i < options_.max_clients; ++i) {
    Client& client = clients_[i];
    if (client.fd < 0) continue;
    if (!client.queue.empty() || client.frames_dropped != 0) {
      sink_log(options_, "%s: client %d (%s) closed: %llu frames sent, %llu dropped, %zu bytes "
               "unsent", bound_uri_.c_str(), client.id, client.peer,
               static_cast<unsigned long long>(client.frames_sent),
               static_cast<unsigned long long>(client.frames_dropped), client.queue.size());
    }
    ::close(client.fd);
    client.fd = -1;
    client.queue.clear();
  }
  return Status::ok();
}

}  // namespace xfeat::stream
