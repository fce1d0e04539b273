#include "platform/stream/sink_uri.h"

#include <cctype>

namespace xfeat::stream {
namespace {

constexpr char kTcpPrefix[] = "tcp://";
constexpr char kFilePrefix[] = "file://";

bool starts_with(const std::string& s, const char* prefix) {
  return s.compare(0, std::char_traits<char>::length(prefix), prefix) == 0;
}

// RFC 3986 scheme: a letter, then letters, digits, '+', '-', '.'; followed by "://".
bool has_scheme(const std::string& s) {
  const size_t colon = s.find("://");
  if (colon == std::string::npos || colon == 0 || !std::isalpha(static_cast<unsigned char>(s[0]))) {
    return false;
  }
  for (size_t i = 1; i < colon; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return false;
  }
  return true;
}

Status parse_tcp(const std::string& uri, SinkUri* out) {
  const std::string rest = uri.substr(std::char_traits<char>::length(kTcpPrefix));
  std::string host, port;
  if (!rest.empty() && rest[0] == '[') {  // [IPv6]:PORT
    const size_t close = rest.find(']');
    if (close == std::string::npos || close + 1 >= rest.size() || rest[close + 1] != ':') {
      return Status::error("match sink '%s': expected tcp://[IPV6]:PORT", uri.c_str());
    }
    host = rest.substr(1, close - 1);
    port = rest.substr(close + 2);
  } else {
    const size_t colon = rest.rfind(':');
    if (colon == std::string::npos) {
      return Status::error("match sink '%s': missing port (expected tcp://HOST:PORT)",
                           uri.c_str());
    }
    host = rest.substr(0, colon);
    port = rest.substr(colon + 1);
  }
  if (host.empty()) {
    return Status::error("match sink '%s': missing host (use 0.0.0.0 for every interface, "
                         "127.0.0.1 for this machine only)", uri.c_str());
  }
  if (port.empty() || port.size() > 5 ||
      port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) > 65535) {
    return Status::error("match sink '%s': bad port '%s' (expected 0..65535)", uri.c_str(),
                         port.c_str());
  }
  out->kind = SinkKind::kTcp;
  out->host = host;
  out->port = std::stoi(port);
  return Status::ok();
}

}  // namespace

Status parse_sink_uri(const std::string& uri, SinkUri* out) {
  *out = SinkUri();
  if (uri.empty()) {
    return Status::error("match sink '': empty URI (use -, a path or tcp://HOST:PORT)");
  }
  if (uri == "-") {
    out->kind = SinkKind::kStdout;
    return Status::ok();
  }
  if (starts_with(uri, kTcpPrefix)) return parse_tcp(uri, out);
  std::string path = uri;
  if (starts_with(uri, kFilePrefix)) {
    path = uri.substr(std::char_traits<char>::length(kFilePrefix));
  } else if (has_scheme(uri)) {
    return Status::error("match sink '%s': unknown scheme '%s' (use -, a path, file://PATH or "
                         "tcp://HOST:PORT)", uri.c_str(), uri.substr(0, uri.find("://")).c_str());
  }
  if (path.empty()) return Status::error("match sink '%s': empty file path", uri.c_str());
  out->kind = SinkKind::kFile;
  out->path = path;
  return Status::ok();
}

}  // namespace xfeat::stream
