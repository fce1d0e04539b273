// One client connection of the live view's server and its non-blocking I/O. A connection serves
// one request (every response says Connection: close):
//   kReading    the request arrives into `request` (bounded: kMaxRequestBytes)
//   kResponding a response head (and body) is going out; then kDraining
//   kStreaming  the head of /stream.mjpg or /tracks went out; each view frame is one message in
//               `stream_buffer`, handed over only when the last one has been sent (else lost)
//   kDraining   our side is shut down; the client's remaining bytes are read and dropped until it
//               closes, so closing never resets the connection before it read our answer
#pragma once

#include <cstddef>
#include <cstdint>

#include "platform/view/http_request.h"
#include "platform/view/view_routes.h"

namespace xfeat::view {

enum class ConnectionState { kFree, kReading, kResponding, kStreaming, kDraining };

struct Connection {
  int fd = -1;
  ConnectionState state = ConnectionState::kFree;
  int64_t deadline_ms = 0;       // of the current state (request, response, drain), or a stall
  int64_t last_progress_ms = 0;  // last time the client took bytes (stream stall detection)
  Route route = Route::kPage;
  char request[kMaxRequestBytes];
  size_t request_size = 0;
  size_t drained = 0;
  // Bytes going out: `head` (response heads, small bodies) then `body`, then nothing.
  char head[2048];
  const uint8_t* out[2] = {nullptr, nullptr};
  size_t out_size[2] = {0, 0};
  size_t out_sent = 0;  // over both pieces
  // Streams only: the message buffer, one of the server's preallocated stream buffers.
  uint8_t* stream_buffer = nullptr;
  uint64_t frames_sent = 0, frames_lost = 0;
  char peer[64] = {};       // "ADDRESS:PORT" of the client, for the log
  int64_t opened_ms = 0;

  bool pending() const { return out_sent < out_size[0] + out_size[1]; }
  // Sets the outgoing bytes (either may be empty).
  void send_later(const void* first, size_t first_size, const void* second, size_t second_size);
};

enum class IoResult { kOk, kClosed };  // kClosed: the peer closed or the socket failed

// Sends what it can of the pending bytes without blocking (MSG_NOSIGNAL: no SIGPIPE).
IoResult send_pending(Connection& c, int64_t now_ms);
// Reads what is there into the request buffer (up to its end).
IoResult read_request_bytes(Connection& c);
// Reads and drops up to `limit` bytes (streams and draining: the client's extra bytes).
IoResult discard_input(Connection& c, size_t limit);

}  // namespace xfeat::view
