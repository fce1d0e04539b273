#include "xfeat/open_sink.h"

#include "platform/stream/fd_sink.h"
#include "platform/stream/sink_uri.h"
#include "platform/stream/tcp_sink.h"

namespace xfeat::stream {

Status open_sink(const char* uri, const SinkOptions& options, std::unique_ptr<MatchSink>* out) {
  out->reset();
  const std::string text = uri != nullptr ? uri : "";
  SinkUri parsed;
  const Status parse = parse_sink_uri(text, &parsed);
  if (!parse) return parse;
  switch (parsed.kind) {
    case SinkKind::kStdout:
      return FdSink::open_stdout(out);
    case SinkKind::kFile:
      return FdSink::open_file(text, parsed.path, out);
    case SinkKind::kTcp: {
      std::unique_ptr<TcpSink> tcp;
      const Status s = TcpSink::open(text, parsed.host, parsed.port, options, &tcp);
      if (s) *out = std::move(tcp);
      return s;
    }
  }
  return Status::error("match sink '%s': unsupported", text.c_str());
}

}  // namespace xfeat::stream
