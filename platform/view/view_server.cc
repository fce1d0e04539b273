#include "platform/view/view_server.h"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>

#include "platform/capture/monotonic_clock.h"
#include "platform/stream/jsonl_format.h"
#include "platform/stream/listen_socket.h"
#include "platform/view/http_response.h"
#include "platform/view/mjpeg_stream.h"
#include "platform/view/sse_stream.h"
#include "platform/view/view_page.h"

namespace xfeat::view {
namespace {

constexpr int kListenBacklog = 64;
constexpr int kMaxAcceptsPerPoll = 64;   // bounds one poll round under a connection flood
constexpr int kDrainTimeoutMs = 2000;
constexpr size_t kMaxDrainBytes = 1 << 20;
constexpr size_t kMaxStatsBytes = 1024;
constexpr int kStreamSendBufferBytes = 128 * 1024;
constexpr char kBusy[] =
    "HTTP/1.1 503 Service Unavailable\r\nContent-Type: text/plain\r\nContent-Length: 24\r\nConnection: close\r\n\r\n"
    "503 too many connections";

int64_t now_ms() { return capture::monotonic_us() / 1000; }


}  // namespace

Status parse_view_address(const std::string& text, ViewOptions* options) {
  std::string host, port;
  const size_t colon = text.rfind(':');
  if (!text.empty() && text[0] == '[') {
    const size_t close = text.find(']');
    if (close == std::string::npos || close + 1 != colon)
      return Status::error("--view '%s': expected [IPv6]:PORT", text.c_str());
    host = text.substr(1, close - 1);
  } else if (colon != std::string::npos) {
    host = text.substr(0, colon);
  }
  port = colon == std::string::npos ? text : text.substr(colon + 1);
  if (host.empty()) host = "127.0.0.1";  // all interfaces only when asked: --view 0.0.0.0:PORT
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(port) > 65535)
    return Status::error("--view '%s': expected HOST:PORT with PORT in 0..65535", text.c_str());
  options->host = host;
  options->port = std::stoi(port);
  return Status::ok();
}

ViewServer::ViewServer(const ViewOptions& options, int width, int height, int capacity)
    : options_(options), feed_(width, height, capacity), encoder_(width, height, options.jpeg_quality) {
  stream_buffer_count_ = 2 * options.max_viewers;
  connection_count_ = stream_buffer_count_ + kMaxOtherConnections;
  jsonl_capacity_ = stream::jsonl_max_bytes(static_cast<size_t>(capacity));
  const size_t mjpeg_bytes = encoder_.capacity() + kMjpegPartOverheadBytes;
  const size_t sse_bytes = jsonl_capacity_ + kMaxStatsBytes + 2 * kSseEventOverheadBytes;
  stream_buffer_bytes_ = std::max(mjpeg_bytes, sse_bytes);
  connections_.reset(new Connection[connection_count_]);
  // Address space for every stream at once; the kernel backs only the pages messages touch.
  stream_storage_.reset(new uint8_t[stream_buffer_bytes_ * stream_buffer_count_]);
  stream_buffer_used_.reset(new bool[stream_buffer_count_]());
  mjpeg_part_.reset(new uint8_t[mjpeg_bytes]);
  jsonl_line_.reset(new char[jsonl_capacity_]);
}

ViewServer::~ViewServer() { stop(); }

Status ViewServer::start(const ViewOptions& options, int width, int height, int capacity,
                         std::unique_ptr<ViewServer>* out) {
  if (options.max_viewers < 1 || options.max_viewers > 64)
    return Status::error("--view: max_viewers %d is outside 1..64", options.max_viewers);
  if (options.fps < 1 || options.fps > 60) return Status::error("--view-fps %d is outside 1..60", options.fps);
  if (options.jpeg_quality < 1 || options.jpeg_quality > 100)
    return Status::error("--view: JPEG quality %d is outside 1..100", options.jpeg_quality);
  stream::ListenSocket listening;
  Status s = stream::listen_on(options.host, options.port, kListenBacklog, "--view", "http", &listening);
  if (!s) return s;
  std::unique_ptr<ViewServer> server(new (std::nothrow) ViewServer(options, width, height, capacity));
  if (!server) {
    ::close(listening.fd);
    return Status::error("--view: cannot allocate the server's buffers");
  }
  server->listen_fd_ = listening.fd;
  server->port_ = listening.port;
  server->url_ = listening.url + "/";
  server->wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (server->wake_fd_ < 0) return Status::error("--view: eventfd failed: %s", std::strerror(errno));
  server->thread_ = std::thread([raw = server.get()] { raw->run(); });
  *out = std::move(server);
  return Status::ok();
}

void ViewServer::stop() {
  if (thread_.joinable()) {
    stopping_.store(true);
    const uint64_t one = 1;
    if (::write(wake_fd_, &one, sizeof one) < 0) {
      // Cannot fail for a non-blocking eventfd far from overflow; the poll timeout ends the loop anyway.
    }
    thread_.join();
  }
  for (int i = 0; i < connection_count_; ++i)
    if (connections_[i].fd >= 0) close_connection(connections_[i]);
  if (listen_fd_ >= 0) ::close(listen_fd_);
  if (wake_fd_ >= 0) ::close(wake_fd_);
  listen_fd_ = wake_fd_ = -1;
}

ViewCounters ViewServer::counters() const {
  std::lock_guard<std::mutex> lock(counters_mutex_);
  ViewCounters c = counters_;
  c.publish_seconds = feed_.publish_seconds();
  c.published = feed_.published();
  return c;
}

void ViewServer::run() {
  const int64_t frame_interval_ms = 1000 / options_.fps;
  int64_t next_frame_ms = now_ms();
  while (!stopping_.load()) {
    const int64_t now = poll_once(now_ms(), next_frame_ms);
    if (now >= next_frame_ms) {
      next_frame_ms = std::max(next_frame_ms + frame_interval_ms, now);
      if (const ViewFrame* frame = feed_.take()) offer_frame(*frame, now);
    }
  }
}

int64_t ViewServer::poll_once(int64_t now, int64_t next_frame_ms) {
  // Fixed-size on the stack: slots are bounded (at most 2 * 64 + 16 connections).
  pollfd fds[2 + 2 * 64 + kMaxOtherConnections];
  int index_of[2 * 64 + kMaxOtherConnections];
  int n = 0;
  fds[n++] = pollfd{wake_fd_, POLLIN, 0};
  fds[n++] = pollfd{listen_fd_, POLLIN, 0};
  int64_t wake_at = next_frame_ms;
  for (int i = 0; i < connection_count_; ++i) {
    Connection& c = connections_[i];
    if (c.state == ConnectionState::kFree) continue;
    // A response in progress waits only to write: a client that half-closed after its request
    // still gets the answer. Streams also read, to notice a client leaving.
    short events = c.state == ConnectionState::kResponding ? 0 : POLLIN;
    if (c.pending() && c.state != ConnectionState::kDraining) events |= POLLOUT;
    index_of[n - 2] = i;
    fds[n++] = pollfd{c.fd, events, 0};
    // The next time expire() has something to do for this connection (a stream: its stall).
    if (c.state != ConnectionState::kStreaming)
      wake_at = std::min(wake_at, c.deadline_ms);
    else if (c.pending())
      wake_at = std::min(wake_at, c.last_progress_ms + options_.stalled_stream_ms);
  }
  const int timeout = static_cast<int>(std::max<int64_t>(0, wake_at - now));
  const int ready = ::poll(fds, static_cast<nfds_t>(n), timeout);
  now = now_ms();
  if (ready > 0) {
    if (fds[1].revents & POLLIN) accept_pending(now);
    for (int k = 2; k < n; ++k) {
      Connection& c = connections_[index_of[k - 2]];
      if (c.fd != fds[k].fd) continue;  // closed and reused meanwhile
      if (fds[k].revents & (POLLIN | POLLHUP | POLLERR)) on_readable(c, now);
      if (c.fd == fds[k].fd && (fds[k].revents & POLLOUT)) on_writable(c, now);
    }
  }
  for (int i = 0; i < connection_count_; ++i)
    if (connections_[i].state != ConnectionState::kFree) expire(connections_[i], now);
  return now;
}

void ViewServer::accept_pending(int64_t now) {
  for (int attempt = 0; attempt < kMaxAcceptsPerPoll; ++attempt) {
    sockaddr_storage address = {};
    socklen_t address_size = sizeof address;
    const int fd = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&address), &address_size,
                             SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      return;  // EAGAIN, or out of descriptors (EMFILE): the backlog waits for the next round
    }
    Connection* slot = nullptr;
    int others = 0;
    for (int i = 0; i < connection_count_; ++i) {
      Connection& c = connections_[i];
      if (c.state == ConnectionState::kFree && !slot) slot = &c;
      if (c.state != ConnectionState::kFree && c.state != ConnectionState::kStreaming) ++others;
    }
    if (!slot || others >= kMaxOtherConnections) {
      // All slots taken: say so without waiting for the request, then close.
      if (::send(fd, kBusy, sizeof kBusy - 1, MSG_NOSIGNAL | MSG_DONTWAIT) < 0) {
        // The client is gone or its buffer full: closing is all that is left.
      }
      ::close(fd);
      std::lock_guard<std::mutex> lock(counters_mutex_);
      ++counters_.refused;
      continue;
    }
    const int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    Connection& c = *slot;
    c.fd = fd;
    c.state = ConnectionState::kReading;
    c.deadline_ms = now + options_.request_timeout_ms;
    c.last_progress_ms = now;
    c.request_size = 0;
    c.drained = 0;
    c.send_later(nullptr, 0, nullptr, 0);
    c.stream_buffer = nullptr;
    c.frames_sent = c.frames_lost = 0;
    c.opened_ms = now;
    stream::format_socket_address(address, c.peer, sizeof c.peer);
  }
}

void ViewServer::on_readable(Connection& c, int64_t now) {
  switch (c.state) {
    case ConnectionState::kReading: {
      const bool peer_done = read_request_bytes(c) == IoResult::kClosed;
      const HttpRequest r = parse_http_request(c.request, c.request_size);
      if (r.state == ParseState::kError) return refuse(c, r.status, now);
      if (r.state == ParseState::kIncomplete) {
        if (peer_done) return close_connection(c);  // left (or reset) before finishing a request
        if (c.request_size >= sizeof c.request) refuse(c, 431, now);
        return;
      }
      const RouteMatch m = find_route(r.method, r.method_size, r.path, r.path_size);
      if (m.status != 0) return refuse(c, m.status, now);
      c.route = m.route;
      if (m.head_only) {  // the head of what GET would send, then close
        const char* type = m.route == Route::kPage          ? "text/html; charset=utf-8"
                           : m.route == Route::kMjpegStream ? kMjpegContentType
                           : m.route == Route::kTrackEvents ? kSseContentType
                                                            : "application/json";
        const size_t n = format_response(200, type, -1, c.head, sizeof c.head);
        c.send_later(c.head, n, nullptr, 0);
        c.state = ConnectionState::kResponding;
        c.deadline_ms = now + options_.response_timeout_ms;
        return on_writable(c, now);
      }
      return start_response(c, now);
    }
    case ConnectionState::kResponding:  // POLLHUP or POLLERR only: the next send tells
      return on_writable(c, now);
    case ConnectionState::kStreaming:  // clients have nothing more to say: 0 or an error means they left
    case ConnectionState::kDraining:
      if (discard_input(c, kMaxDrainBytes) == IoResult::kClosed) close_connection(c);
      return;
    case ConnectionState::kFree:
      return;
  }
}

void ViewServer::start_response(Connection& c, int64_t now) {
  c.deadline_ms = now + options_.response_timeout_ms;
  c.state = ConnectionState::kResponding;
  switch (c.route) {
    case Route::kPage: {
      const size_t n = format_response(200, "text/html; charset=utf-8", static_cast<long>(kViewPageSize), c.head,
                                       sizeof c.head);
      c.send_later(c.head, n, kViewPage, kViewPageSize);
      break;
    }
    case Route::kStats: {
      char body[kMaxStatsBytes];
      const size_t body_size = format_stats(body, sizeof body);
      const size_t n = format_response(200, "application/json", static_cast<long>(body_size), c.head, sizeof c.head);
      if (n + body_size > sizeof c.head) return refuse(c, 503, now);
      std::memcpy(c.head + n, body, body_size);
      c.send_later(c.head, n + body_size, nullptr, 0);
      break;
    }
    case Route::kMjpegStream:
    case Route::kTrackEvents: {
      const bool mjpeg = c.route == Route::kMjpegStream;
      uint8_t* buffer = stream_count(c.route) < options_.max_viewers ? take_stream_buffer() : nullptr;
      if (!buffer) return refuse(c, 503, now);
      c.stream_buffer = buffer;
      // A viewer a frame or two behind loses frames instead of queueing seconds of video in
      // the kernel: latency stays low, and slowness shows up in the counters.
      setsockopt(c.fd, SOL_SOCKET, SO_SNDBUF, &kStreamSendBufferBytes, sizeof kStreamSendBufferBytes);
      const size_t n = format_response(200, mjpeg ? kMjpegContentType : kSseContentType, -1, c.head, sizeof c.head);
      // SSE: the browser reconnects one second after the stream breaks.
      const char* retry = mjpeg ? "" : "retry: 1000\n\n";
      std::memcpy(c.head + n, retry, std::strlen(retry));
      c.send_later(c.head, n + std::strlen(retry), nullptr, 0);
      c.state = ConnectionState::kStreaming;
      std::lock_guard<std::mutex> lock(counters_mutex_);
      ++counters_.viewers_served;
      ++counters_.viewers;
      break;
    }
  }
  on_writable(c, now);
}

void ViewServer::on_writable(Connection& c, int64_t now) {
  if (send_pending(c, now) == IoResult::kClosed) return close_connection(c);
  if (!c.pending() && c.state == ConnectionState::kResponding) start_draining(c, now);
}

void ViewServer::refuse(Connection& c, int status, int64_t now) {
  const size_t n = format_response(status, nullptr, 0, c.head, sizeof c.head);
  c.send_later(c.head, n, nullptr, 0);
  c.state = ConnectionState::kResponding;
  c.deadline_ms = now + options_.response_timeout_ms;
  {
    std::lock_guard<std::mutex> lock(counters_mutex_);
    ++counters_.refused;
  }
  on_writable(c, now);
}

void ViewServer::start_draining(Connection& c, int64_t now) {
  ::shutdown(c.fd, SHUT_WR);
  c.state = ConnectionState::kDraining;
  c.deadline_ms = now + kDrainTimeoutMs;
}

void ViewServer::close_connection(Connection& c) {
  if (c.stream_buffer) {
    // One line per viewer stream, so a run's log says who lost what (the stalled one too).
    std::fprintf(stderr, "xfeat view: %s %s closed after %.1f s: %llu sent, %llu lost%s\n", c.peer,
                 c.route == Route::kMjpegStream ? "/stream.mjpg" : "/tracks", (now_ms() - c.opened_ms) / 1000.0,
                 static_cast<unsigned long long>(c.frames_sent), static_cast<unsigned long long>(c.frames_lost),
                 stopping_.load() ? " (server stopping)" : c.pending() ? " (stalled or gone)" : "");
    const int index = static_cast<int>((c.stream_buffer - stream_storage_.get()) / stream_buffer_bytes_);
    stream_buffer_used_[index] = false;
    c.stream_buffer = nullptr;
    std::lock_guard<std::mutex> lock(counters_mutex_);
    --counters_.viewers;
  }
  ::close(c.fd);
  c.fd = -1;
  c.state = ConnectionState::kFree;
  c.send_later(nullptr, 0, nullptr, 0);
}

void ViewServer::expire(Connection& c, int64_t now) {
  switch (c.state) {
    case ConnectionState::kReading:
      if (now >= c.deadline_ms) refuse(c, 408, now);  // slowloris: the request never completed
      return;
    case ConnectionState::kResponding:
    case ConnectionState::kDraining:
      if (now >= c.deadline_ms) close_connection(c);
      return;
    case ConnectionState::kStreaming:
      // A stream that took nothing for so long is a stalled client, not a slow one.
      if (c.pending() && now - c.last_progress_ms >= options_.stalled_stream_ms) close_connection(c);
      return;
    case ConnectionState::kFree:
      return;
  }
}

int ViewServer::stream_count(Route route) const {
  int n = 0;
  for (int i = 0; i < connection_count_; ++i)
    if (connections_[i].state == ConnectionState::kStreaming && connections_[i].route == route) ++n;
  return n;
}

uint8_t* ViewServer::take_stream_buffer() {
  for (int i = 0; i < stream_buffer_count_; ++i)
    if (!stream_buffer_used_[i]) {
      stream_buffer_used_[i] = true;
      return stream_storage_.get() + static_cast<size_t>(i) * stream_buffer_bytes_;
    }
  return nullptr;
}

size_t ViewServer::format_stats(char* buf, size_t cap) {
  const ViewCounters c = counters();
  return stats_.format_json(c, buf, cap);
}

void ViewServer::offer_frame(const ViewFrame& frame, int64_t now) {
  stats_.add(frame);
  // Who can take a message now: a client still sending the last one loses this frame.
  bool mjpeg_ready = false;
  for (int i = 0; i < connection_count_; ++i) {
    const Connection& c = connections_[i];
    if (c.state == ConnectionState::kStreaming && c.route == Route::kMjpegStream && !c.pending()) mjpeg_ready = true;
  }
  mjpeg_part_size_ = 0;
  if (mjpeg_ready) {
    const auto start = capture::monotonic_us();
    if (encoder_.encode(frame.image())) {
      mjpeg_part_size_ = format_mjpeg_part(encoder_.data(), encoder_.size(), mjpeg_part_.get(),
                                           encoder_.capacity() + kMjpegPartOverheadBytes);
      std::lock_guard<std::mutex> lock(counters_mutex_);
      ++counters_.view_frames;
      counters_.jpeg_seconds += (capture::monotonic_us() - start) * 1e-6;
      counters_.jpeg_bytes += encoder_.size();
    }
  }
  size_t jsonl_size = 0;
  if (!stream::format_jsonl(frame.tracks, stream::JsonlOptions{frame.facts.reference_mode}, jsonl_line_.get(),
                            jsonl_capacity_, &jsonl_size))
    jsonl_size = 0;
  char stats[kMaxStatsBytes];
  const size_t stats_size = format_stats(stats, sizeof stats);

  uint64_t sent = 0, lost = 0;
  for (int i = 0; i < connection_count_; ++i) {
    Connection& c = connections_[i];
    if (c.state != ConnectionState::kStreaming) continue;
    if (c.pending()) {
      ++c.frames_lost;
      ++lost;
      continue;
    }
    size_t size = 0;
    if (c.route == Route::kMjpegStream) {
      if (mjpeg_part_size_ == 0) continue;
      std::memcpy(c.stream_buffer, mjpeg_part_.get(), mjpeg_part_size_);
      size = mjpeg_part_size_;
    } else {
      // Figures first: they carry the geometry the page needs to place the tracks.
      if (stats_size > 0) append_sse_event("stats", stats, stats_size, c.stream_buffer, stream_buffer_bytes_, &size);
      if (jsonl_size > 0) append_sse_event("tracks", jsonl_line_.get(), jsonl_size, c.stream_buffer, stream_buffer_bytes_, &size);
    }
    c.send_later(c.stream_buffer, size, nullptr, 0);
    c.last_progress_ms = now;  // the stall clock starts with the message
    ++c.frames_sent;
    ++sent;
    on_writable(c, now);
  }
  std::lock_guard<std::mutex> lock(counters_mutex_);
  counters_.frames_sent += sent;
  counters_.frames_lost += lost;
}

}  // namespace xfeat::view
