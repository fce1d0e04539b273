// Settings for open_sink(). Defaults suit a small ARM board streaming to a few local programs.
#pragma once

#include <cstddef>

namespace xfeat::stream {

// Receives one line of text (no trailing newline) per event: client connected or gone, frames
// too large for a queue. Called on the writing thread; must not block for long.
using SinkLogFn = void (*)(void* context, const char* message);

struct SinkOptions {
  // TCP: clients served at once (at most kMaxSinkClients); later ones are refused and logged.
  int max_clients = 4;
  // TCP: per-client send queue, preallocated at open. Must hold the largest frame (a binary
  // frame of 4096 tracks is 114,796 bytes; a JSONL one up to ~400 KB). A client whose queue
  // cannot take a whole frame loses that frame.
  size_t queue_bytes = 1u << 20;
  // TCP: SO_SNDBUF per client, 0 = kernel default. Smaller = less latency hidden in the kernel
  // before a slow client starts losing frames.
  int socket_send_buffer_bytes = 0;
  // TCP: how long close() keeps flushing queued frames to clients that are still reading.
  int close_linger_ms = 200;
  // Null = one line on stderr per event.
  SinkLogFn log = nullptr;
  void* log_context = nullptr;
};

}  // namespace xfeat::stream
