// What a match-sink URI names: "-" (stdout), "tcp://HOST:PORT" (a TCP server), "file://PATH" or
// any other text (a file path). Other "scheme://" prefixes are refused, so a typo such as
// "tpc://..." is an error rather than a file with a strange name.
#pragma once

#include <string>

#include "xfeat/status.h"

namespace xfeat::stream {

enum class SinkKind { kStdout, kFile, kTcp };

struct SinkUri {
  SinkKind kind = SinkKind::kStdout;
  std::string path;  // kFile
  std::string host;  // kTcp, without IPv6 brackets
  int port = 0;      // kTcp, 0..65535 (0 = kernel's choice)
};

Status parse_sink_uri(const std::string& uri, SinkUri* out);

}  // namespace xfeat::stream
