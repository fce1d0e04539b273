#include "platform/stream/tcp_sink.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>
#include <system_error>

#include "platform/stream/listen_socket.h"
#include "platform/stream/sink_log.h"

namespace xfeat::stream {
namespace {

constexpr int kListenBacklog = 64;
// Bounds one round of the I/O loop under a flood of connection attempts.
constexpr int kMaxAcceptsPerRound = 16;
// close() gives clients that keep reading at most this long to receive their queue.
constexpr int64_t kCloseLimitMs = 5000;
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

TcpSink::~TcpSink() {
  close();
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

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
  sink->wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (sink->wake_fd_ < 0) {
    return Status::error("match sink '%s': eventfd failed: %s", uri.c_str(), std::strerror(errno));
  }
  sink->open_ = true;
  try {
    sink->io_thread_ = std::thread(&TcpSink::run, sink.get());
  } catch (const std::system_error& e) {
    sink->open_ = false;
    return Status::error("match sink '%s': cannot start its I/O thread: %s", uri.c_str(), e.what());
  }
  sink_log(options, "%s: listening", sink->bound_uri_.c_str());
  *out = std::move(sink);
  return Status::ok();
}

void TcpSink::run() {
  pollfd fds[2 + kMaxSinkClients];
  Client* polled[kMaxSinkClients];
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    int64_t now = monotonic_ms();
    if (closing_ && closing_done(now)) break;
    nfds_t n = 0;
    fds[n++] = {wake_fd_, POLLIN, 0};
    if (!closing_) fds[n++] = {listen_fd_, POLLIN, 0};
    const nfds_t first_client = n;
    for (int i = 0; i < options_.max_clients; ++i) {
      Client& client = clients_[i];
      if (client.fd < 0) continue;
      polled[n - first_client] = &client;
      fds[n++] = {client.fd, static_cast<short>(POLLIN | (client.queue.empty() ? 0 : POLLOUT)), 0};
    }
    const int timeout = poll_timeout_ms(now);
    lock.unlock();
    const int ready = ::poll(fds, n, timeout);
    lock.lock();
    if (ready < 0) continue;  // EINTR; other errors cannot happen with these arguments

    if (fds[0].revents & POLLIN) {
      uint64_t wakes;
      if (::read(wake_fd_, &wakes, sizeof wakes) < 0) {
        // EAGAIN: another round already consumed it
      }
    }
    now = monotonic_ms();
    // Clients first: a slot freed here is what a new connection gets below.
    for (nfds_t i = first_client; i < n; ++i) {
      Client& client = *polled[i - first_client];
      const short events = fds[i].revents;
      if (events & POLLIN) discard_input(client);
      if (client.fd >= 0 && (events & (POLLOUT | POLLERR | POLLHUP))) flush_client(client, now);
      if (client.fd >= 0 && (events & (POLLERR | POLLHUP)) && client.queue.empty()) {
        int error = 0;
        socklen_t size = sizeof error;
        getsockopt(client.fd, SOL_SOCKET, SO_ERROR, &error, &size);
        disconnect(client, error);
      }
    }
    if (!closing_ && (fds[1].revents & POLLIN)) accept_pending();
    if (closing_) {
      // Clients that have everything, or whose queue stopped moving, are done.
      for (int i = 0; i < options_.max_clients; ++i) {
        Client& client = clients_[i];
        if (client.fd >= 0 && (client.queue.empty() ||
                               now - client.last_progress_ms >= options_.close_linger_ms)) {
          close_client(client);
        }
      }
    } else {
      evict_stalled(now);
    }
  }
  for (int i = 0; i < options_.max_clients; ++i) {
    if (clients_[i].fd >= 0) close_client(clients_[i]);
  }
}

int TcpSink::poll_timeout_ms(int64_t now_ms) const {
  // Wakes for the next client that could be evicted (or, closing, given up on).
  const int64_t limit = closing_ ? options_.close_linger_ms : options_.evict_after_ms;
  if (!closing_ && limit <= 0) return -1;
  int64_t soonest = closing_ ? close_deadline_ms_ : INT64_MAX;
  for (int i = 0; i < options_.max_clients; ++i) {
    const Client& client = clients_[i];
    if (client.fd >= 0 && !client.queue.empty()) {
      soonest = std::min(soonest, client.last_progress_ms + std::max<int64_t>(limit, 0));
    }
  }
  if (soonest == INT64_MAX) return -1;
  return static_cast<int>(std::clamp<int64_t>(soonest - now_ms, 0, INT32_MAX));
}

bool TcpSink::closing_done(int64_t now_ms) const {
  if (now_ms >= close_deadline_ms_) return true;
  for (int i = 0; i < options_.max_clients; ++i) {
    if (clients_[i].fd >= 0) return false;
  }
  return true;
}

void TcpSink::accept_pending() {
  for (int attempt = 0; attempt < kMaxAcceptsPerRound; ++attempt) {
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
    Client* slot = slot_for_new_client(peer);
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
    slot->connected_ms = slot->last_progress_ms = monotonic_ms();
    slot->frames_sent = 0;
    slot->frames_dropped = 0;
    ++totals_.clients_accepted;
    sink_log(options_, "%s: client %d (%s) connected", bound_uri_.c_str(), slot->id, slot->peer);
  }
}

TcpSink::Client* TcpSink::slot_for_new_client(const char* peer) {
  // A free slot, or the client furthest behind: longest stalled, then most queued, then oldest.
  const int64_t now = monotonic_ms();
  Client* victim = nullptr;
  int64_t victim_stall = 0;
  for (int i = 0; i < options_.max_clients; ++i) {
    Client& client = clients_[i];
    if (client.fd < 0) return &client;
    const int64_t stall = client.queue.empty() ? -1 : now - client.last_progress_ms;
    const bool worse =
        victim == nullptr || stall > victim_stall ||
        (stall == victim_stall && (client.queue.size() > victim->queue.size() ||
                                   (client.queue.size() == victim->queue.size() &&
                                    client.connected_ms < victim->connected_ms)));
    if (worse) victim = &client, victim_stall = stall;
  }
  char why[96];
  std::snprintf(why, sizeof why, "all %d slots busy: made room for %s", options_.max_clients, peer);
  evict(*victim, why);
  ++totals_.clients_displaced;
  return victim;
}

void TcpSink::discard_input(Client& client) {
  // Clients have nothing to say; what they send is read and dropped so it cannot pile up. The
  // end of their input (or a reset) means they are gone.
  uint8_t scratch[512];
  for (int round = 0; round < 8; ++round) {
    const ssize_t got = ::recv(client.fd, scratch, sizeof scratch, MSG_DONTWAIT);
    if (got > 0) continue;
    if (got < 0 && (errno == EINTR || would_block(errno))) return;
    disconnect(client, got < 0 ? errno : 0);
    return;
  }
}

void TcpSink::flush_client(Client& client, int64_t now_ms) {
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
      client.last_progress_ms = now_ms;
      continue;
    }
    if (sent < 0 && errno == EINTR) continue;
    if (sent < 0 && would_block(errno)) return;
    disconnect(client, sent < 0 ? errno : EPIPE);
    return;
  }
}

void TcpSink::evict_stalled(int64_t now_ms) {
  if (options_.evict_after_ms <= 0) return;
  for (int i = 0; i < options_.max_clients; ++i) {
    Client& client = clients_[i];
    if (client.fd < 0 || client.queue.empty()) continue;
    const int64_t stalled = now_ms - client.last_progress_ms;
    if (stalled < options_.evict_after_ms) continue;
    char why[96];
    std::snprintf(why, sizeof why, "fell behind: %zu bytes queued, none taken for %lld ms",
                  client.queue.size(), static_cast<long long>(stalled));
    evict(client, why);
  }
}

void TcpSink::disconnect(Client& client, int error) {
  drop(client, "disconnected", error != 0 ? std::strerror(error) : "closed by the peer");
  ++totals_.clients_disconnected;
}

void TcpSink::evict(Client& client, const char* why) {
  drop(client, "evicted", why);
  ++totals_.clients_evicted;
}

void TcpSink::drop(Client& client, const char* event, const char* why) {
  sink_log(options_, "%s: client %d (%s) %s (%s) after %llu frames sent, %llu dropped",
           bound_uri_.c_str(), client.id, client.peer, event, why,
           static_cast<unsigned long long>(client.frames_sent),
           static_cast<unsigned long long>(client.frames_dropped));
  ::close(client.fd);
  client.fd = -1;
  client.queue.clear();
}

void TcpSink::close_client(Client& client) {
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

void TcpSink::wake() {
  const uint64_t one = 1;
  if (::write(wake_fd_, &one, sizeof one) < 0) {
    // EAGAIN: the counter is full, so the thread is due to wake anyway
  }
}

Status TcpSink::write(const uint8_t* bytes, size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!open_) return Status::error("match sink '%s': write after close", uri_.c_str());
  const int64_t now = monotonic_ms();
  for (int i = 0; i < options_.max_clients; ++i) {
    Client& client = clients_[i];
    if (client.fd < 0) continue;
    // Whole frames only: a frame that does not fit in what the queue has free is lost whole.
    if (client.queue.free_space() < n) {
      ++client.frames_dropped;
      ++totals_.frames_dropped;
      if (n > client.queue.capacity() && !warned_oversized_frame_) {
        warned_oversized_frame_ = true;
        sink_log(options_, "%s: a frame of %zu bytes exceeds the client queue (%zu bytes); raise "
                 "queue_bytes", bound_uri_.c_str(), n, client.queue.capacity());
      }
      continue;
    }
    if (client.queue.empty()) client.last_progress_ms = now;  // its stall clock starts now
    client.queue.push(bytes, n);
    ++client.frames_sent;
    ++totals_.frames_sent;
  }
  ++totals_.frames_written;
  wake();
  return Status::ok();
}

Status TcpSink::flush() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!open_) return Status::error("match sink '%s': flush after close", uri_.c_str());
  return Status::ok();  // the I/O thread moves queued bytes as the sockets take them
}

SinkStats TcpSink::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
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
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!open_ && !io_thread_.joinable()) {
      if (listen_fd_ >= 0) ::close(listen_fd_), listen_fd_ = -1;
      return Status::ok();
    }
    open_ = false;
    closing_ = true;
    close_deadline_ms_ = monotonic_ms() + kCloseLimitMs;
  }
  wake();
  // The thread flushes what clients still read (close_linger_ms without progress ends a client,
  // kCloseLimitMs ends them all), then closes them.
  if (io_thread_.joinable()) io_thread_.join();
  if (listen_fd_ >= 0) ::close(listen_fd_), listen_fd_ = -1;
  return Status::ok();
}

}  // namespace xfeat::stream
