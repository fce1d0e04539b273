// Where encoded match-stream frames go: stdout, a file, or TCP clients (open_sink.h builds one
// from a URI). The sink only moves bytes; the format (JSONL or binary) is the encoder's business.
//
// One producer thread calls write() once per frame with the whole frame; sinks never split a
// frame: a reader sees each frame completely or, on a lossy sink, not at all.
#pragma once

#include <cstddef>
#include <cstdint>

#include "xfeat/status.h"

namespace xfeat::stream {

// Upper bound on clients reported (and accepted) by one sink; stats stay a fixed-size value.
constexpr int kMaxSinkClients = 16;

struct SinkClientStats {
  int id = 0;                   // 1, 2, ... in order of connection (never reused)
  char peer[64] = {};           // "127.0.0.1:40122", "stdout" or the file path
  uint64_t frames_sent = 0;     // handed to the client (written, or queued behind earlier bytes)
  uint64_t frames_dropped = 0;  // skipped whole because the client was too slow
  size_t queued_bytes = 0;      // waiting in the client's send queue
};

struct SinkStats {
  uint64_t frames_written = 0;  // write() calls that were accepted
  // Summed over every client the sink ever had, including disconnected ones.
  uint64_t frames_sent = 0;
  uint64_t frames_dropped = 0;
  uint64_t clients_accepted = 0;
  uint64_t clients_disconnected = 0;
  uint64_t clients_rejected = 0;  // turned away because every client slot was taken
  int client_count = 0;           // currently connected: entries of `clients`
  SinkClientStats clients[kMaxSinkClients];
};

class MatchSink {
 public:
  virtual ~MatchSink() = default;

  // Sends one whole frame. Lossy sinks (TCP) return ok when a client drops it; an error means
  // the sink itself failed (a file write error, a closed sink).
  virtual Status write(const uint8_t* bytes, size_t n) = 0;
  // Moves queued bytes (and accepts waiting clients) without a new frame; never blocks. Call it
  // when the pipeline is idle so slow clients still get the last frames.
  virtual Status flush() { return Status::ok(); }
  virtual SinkStats stats() const = 0;
  // Flushes what can be flushed (bounded in time for TCP) and releases the sink; idempotent.
  virtual Status close() = 0;
  // The URI it was opened with, with the actual port when "tcp://HOST:0" let the kernel choose.
  virtual const char* uri() const = 0;
};

}  // namespace xfeat::stream
