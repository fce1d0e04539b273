// The match stream as a TCP server: listens on HOST:PORT and sends every frame to each connected
// client. Built so that no client can stall the pipeline or lock other clients out:
//  - write() only copies the frame into each client's preallocated queue (SinkOptions::queue_bytes)
//    and wakes the sink's own I/O thread; it never touches a socket, so it never waits;
//  - the I/O thread poll()s the listening socket, every client and a wake-up eventfd: connections
//    are accepted as they arrive whatever the frame rate, queued bytes move as the sockets take
//    them (non-blocking, MSG_NOSIGNAL: a vanished client gives EPIPE, not SIGPIPE), and a client
//    that closes or resets is noticed even while no frame is written;
//  - when a whole frame does not fit in a client's queue, that client loses the frame (counted per
//    client and in total). Frames are never split, so a client's byte stream stays parseable;
//  - a client whose queued bytes have not moved for SinkOptions::evict_after_ms is evicted;
//  - when every slot is taken, a new client is served anyway: the client furthest behind (longest
//    stalled, then most bytes queued, then the oldest connection) is evicted to make room. So
//    connections that never read cannot keep a reader out, even at a frame rate too low for them
//    to fall behind; the price is that a flood of new connections rotates the slots;
//  - every event (connected, gone, evicted) is logged once, with the client's counts.
// Nothing is allocated after open(): the queues, the client table and the thread exist from then.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "platform/stream/byte_ring.h"
#include "xfeat/match_sink.h"
#include "xfeat/sink_options.h"

namespace xfeat::stream {

class TcpSink final : public MatchSink {
 public:
  // Binds HOST:PORT (a numeric address or a name such as "localhost"; PORT 0 = kernel's choice),
  // allocates every client queue and starts the I/O thread. `uri` is what the user wrote.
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
    int64_t connected_ms = 0;
    int64_t last_progress_ms = 0;  // last time the socket took bytes, or the queue was empty
    uint64_t frames_sent = 0;
    uint64_t frames_dropped = 0;
  };

  TcpSink(const std::string& uri, const SinkOptions& options);
  // The I/O thread's loop and its steps; all but run() are called with mutex_ held.
  void run();
  void accept_pending();
  Client* slot_for_new_client(const char* peer);
  void discard_input(Client& client);
  void flush_client(Client& client, int64_t now_ms);
  void evict_stalled(int64_t now_ms);
  int poll_timeout_ms(int64_t now_ms) const;
  bool closing_done(int64_t now_ms) const;
  void disconnect(Client& client, int error);
  void evict(Client& client, const char* why);
  void drop(Client& client, const char* event, const char* why);  // logs it, closes the socket
  void close_client(Client& client);
  void wake();

  std::string uri_;
  std::string bound_uri_;
  SinkOptions options_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;  // eventfd: write() and close() wake the I/O thread through it
  int port_ = 0;
  std::unique_ptr<uint8_t[]> queue_storage_;
  std::unique_ptr<Client[]> clients_;
  std::thread io_thread_;

  mutable std::mutex mutex_;  // guards everything below and the clients' queues and counts
  bool open_ = false;         // false once close() began: write() refuses
  bool closing_ = false;      // the I/O thread flushes what is left, then closes every client
  int64_t close_deadline_ms_ = 0;
  int next_client_id_ = 1;
  bool warned_oversized_frame_ = false;
  SinkStats totals_;  // counters only; the per-client part is filled in by stats()
};

}  // namespace xfeat::stream
