// `xfeat track --view HOST:PORT`: the live view's HTTP/1.1 server, on its own thread inside the
// tracking process. The tracker publishes each frame into feed() (a copy into a preallocated slot,
// newest wins) and never waits for the server; the server thread, at most ViewOptions::fps times a
// second, takes the newest frame, encodes it as JPEG and offers it to every stream:
//   - a client still sending its previous message loses this one (counted per client and in
//     total): a slow or stalled browser loses view frames, the tracker none;
//   - routes are fixed (view_routes.h), requests bounded (http_request.h), and every request only
//     reads: nothing a client sends changes the tracker's state;
//   - at most max_viewers stream connections of each kind (/stream.mjpg, /tracks) and
//     kMaxOtherConnections others at once; one more gets 503 and is closed;
//   - timeouts (ViewOptions): for the request to arrive (slowloris), for a response to be taken,
//     and for a stream that takes nothing (a stalled client, closed; its losses stay counted).
// Everything is allocated in start(): connection slots, stream buffers, the JPEG encoder (whose
// per-image pools libjpeg allocates on the server thread, jpeg_encoder.h).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "platform/view/jpeg_encoder.h"
#include "platform/view/view_connection.h"
#include "platform/view/view_feed.h"
#include "platform/view/view_stats.h"
#include "xfeat/status.h"

namespace xfeat::view {

constexpr int kDefaultMaxViewers = 8;
constexpr int kMaxOtherConnections = 16;  // page loads, /stats, requests being read

struct ViewOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: the kernel's choice (tests)
  int fps = 10;     // view frames per second at most
  int jpeg_quality = 75;
  int max_viewers = kDefaultMaxViewers;
  int request_timeout_ms = 5000;   // connect to end of request headers (slowloris)
  int response_timeout_ms = 10000;  // a page or status response taken, or the connection closed
  int stalled_stream_ms = 30000;    // a stream that took no byte for this long is closed
};

// "HOST:PORT", "[IPv6]:PORT" or ":PORT" / "PORT" (host 127.0.0.1) into options->host and port.
Status parse_view_address(const std::string& text, ViewOptions* options);

class ViewServer {
 public:
  // Binds, allocates everything for frames up to width x height with `capacity` tracks, and starts
  // the server thread.
  static Status start(const ViewOptions& options, int width, int height, int capacity,
                      std::unique_ptr<ViewServer>* out);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  ViewFeed& feed() { return feed_; }
  const char* url() const { return url_.c_str(); }  // "http://HOST:PORT/"
  int port() const { return port_; }
  // Counters so far (any thread; the server thread updates them under a mutex once per event).
  ViewCounters counters() const;
  // Closes every connection and joins the thread. Safe to call twice.
  void stop();

 private:
  ViewServer(const ViewOptions& options, int width, int height, int capacity);
  void run();
  int64_t poll_once(int64_t now_ms, int64_t next_frame_ms);
  void accept_pending(int64_t now_ms);
  void on_readable(Connection& c, int64_t now_ms);
  void on_writable(Connection& c, int64_t now_ms);
  void start_response(Connection& c, int64_t now_ms);
  void refuse(Connection& c, int status, int64_t now_ms);
  void start_draining(Connection& c, int64_t now_ms);
  void close_connection(Connection& c);
  void expire(Connection& c, int64_t now_ms);
  void offer_frame(const ViewFrame& frame, int64_t now_ms);
  size_t format_stats(char* buf, size_t cap);
  int stream_count(Route route) const;
  uint8_t* take_stream_buffer();

  ViewOptions options_;
  ViewFeed feed_;
  JpegEncoder encoder_;
  ViewStats stats_;
  std::string url_;
  int port_ = 0;
  int listen_fd_ = -1;
  int wake_fd_ = -1;  // eventfd: stop() wakes the poll
  std::atomic<bool> stopping_{false};
  std::thread thread_;

  int connection_count_ = 0;
  std::unique_ptr<Connection[]> connections_;
  size_t stream_buffer_bytes_ = 0;
  int stream_buffer_count_ = 0;
  std::unique_ptr<uint8_t[]> stream_storage_;
  std::unique_ptr<bool[]> stream_buffer_used_;
  // One view frame's messages, built once and copied to each stream.
  std::unique_ptr<uint8_t[]> mjpeg_part_;
  size_t mjpeg_part_size_ = 0;
  std::unique_ptr<char[]> jsonl_line_;
  size_t jsonl_capacity_ = 0;

  mutable std::mutex counters_mutex_;
  ViewCounters counters_;
};

}  // namespace xfeat::view
