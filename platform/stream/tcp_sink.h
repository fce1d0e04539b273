// The match stream as a TCP server: listens on HOST:PORT and sends every frame to each connected
// client. Built so that no client can stall the pipeline:
//  - everything happens inside write(), on the caller's thread: pending connections are accepted
//    (non-blocking accept), then each client's queue is flushed and the new frame handed over;
//  - sockets are non-blocking and sends use MSG_NOSIGNAL, so write() never waits and a vanished
//    client gives EPIPE, not SIGPIPE;
//  - each client has a preallocated queue (SinkOptions::queue_bytes) for what its socket cannot
//    take yet; when a whole frame does not fit, that client loses the frame (counted per client
//    and in total). Frames are never split, so a client's byte stream stays parseable;
//  - a send error (reset, broken pipe) frees the client's slot and is logged once.
// Queued bytes only move when write(), flush() or close() is called: at camera rates that is
// every few tens of milliseconds; an idle pipeline calls flush().
#pragma once

#include <memory>
#include <string>

#include "platform/stream/byte_ring.h"
#include "xfeat/match_sink.h"
#include "xfeat/sink_options.h"

namespace xfeat::stream {

class TcpSink final : public MatchSink {
 public:
  // Binds HOST:PORT (a numeric address or a name such as "localhost"; PORT 0 = kernel's choice)
  // and allocates every client queue. `uri` is what the user wrote, for messages.
  static Status open(const std::string& uri, const std::string& host, int port,
                     const SinkOptions& options, std::unique_ptr<TcpSink>* out);

  ~TcpSink() override;
  Status write(const uint8_t* bytes, size_t n) override;
  Status flush() override;
  SinkStats stats() const override;
  Status close() override;
  const char* uri() const override { return bound_uri_.c_str(); }

  int port() const { return port_; }  // the bound port, also when 0 was asked for

 private:
  struct Client {
    int fd = -1;
    int id = 0;
    char peer[64] = {};
    ByteRing queue;
    uint64_t frames_sent = 0;
    uint64_t frames_dropped = 0;
  };

  TcpSink(const std::string& uri, const SinkOptions& options);
  void accept_pending();
  bool flush_client(Client& client);  // false when the client is gone
  void send_frame(Client& client, const uint8_t* bytes, size_t n);
  void disconnect(Client& client, int error);

  std::string uri_;
  std::string bound_uri_;
  SinkOptions options_;
  int listen_fd_ = -1;
  int port_ = 0;
  std::unique_ptr<uint8_t[]> queue_storage_;
  std::unique_ptr<Client[]> clients_;
  int next_client_id_ = 1;
  bool warned_oversized_frame_ = false;
  SinkStats totals_;  // counters only; the per-client part is filled in by stats()
};

}  // namespace xfeat::stream
