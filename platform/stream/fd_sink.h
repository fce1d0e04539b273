// The match stream to stdout or to a file. Writes block, like any file or pipe: a reader on the
// other end of a pipe that stops reading stalls the writer (use tcp:// for live consumers that
// may fall behind). A write error (disk full, reader gone) is returned as a Status naming the URI.
#pragma once

#include <memory>
#include <string>

#include "xfeat/match_sink.h"

namespace xfeat::stream {

class FdSink final : public MatchSink {
 public:
  // "-" for stdout. Ignores SIGPIPE if it still has its default action, so a pipe reader that
  // exits makes write() fail with EPIPE instead of killing the process.
  static Status open_stdout(std::unique_ptr<MatchSink>* out);
  // Creates or truncates `path`; `uri` is what the user wrote, for messages.
  static Status open_file(const std::string& uri, const std::string& path,
                          std::unique_ptr<MatchSink>* out);

  ~FdSink() override;
  Status write(const uint8_t* bytes, size_t n) override;
  SinkStats stats() const override;
  Status close() override;
  const char* uri() const override { return uri_.c_str(); }

 private:
  FdSink(int fd, bool owns_fd, std::string uri);

  int fd_;
  bool owns_fd_;
  std::string uri_;
  SinkStats stats_;
};

}  // namespace xfeat::stream
