// The request parser of the live view's HTTP server (view_server.h): untrusted bytes from the
// network in, a method and a path out, or the status that refuses them. It reads only what the
// server has buffered (at most kMaxRequestBytes), never allocates, and decides as early as it can:
// bytes that cannot start an HTTP request are refused before a line end arrives, a request line
// longer than kMaxRequestLineBytes before the rest of it arrives.
//
// Accepted: `METHOD SP /path[?query] SP HTTP/1.x CRLF`, then at most kMaxHeaderCount `name: value`
// lines, then an empty line (bare LF is taken for CRLF, as RFC 9112 allows). Header values are
// checked for control bytes and otherwise ignored: no route depends on them, and a request body
// is never read (every route is GET/HEAD; a request announcing a body is refused).
#pragma once

#include <cstddef>

namespace xfeat::view {

constexpr size_t kMaxRequestLineBytes = 2048;  // longer: 414 URI Too Long
constexpr int kMaxHeaderCount = 32;            // more: 431
constexpr size_t kMaxRequestBytes = 8192;      // request line and headers; more: 431
constexpr size_t kMaxMethodBytes = 16;

enum class ParseState {
  kIncomplete,  // a valid prefix: wait for more bytes
  kComplete,    // method, path and headers are valid; the request ends at `length`
  kError,       // refuse with `status` and close
};

struct HttpRequest {
  ParseState state = ParseState::kIncomplete;
  int status = 0;  // kError: 400, 414 or 431
  // kComplete: pointers into the parsed bytes (valid while they are), not NUL-terminated.
  const char* method = nullptr;
  size_t method_size = 0;
  const char* path = nullptr;  // target without its query
  size_t path_size = 0;
  int header_count = 0;
  size_t length = 0;  // bytes of request line and headers, final empty line included
};

// Parses data[0, n) (everything received so far on one connection; n <= kMaxRequestBytes is the
// caller's buffer limit, more is refused with 431).
HttpRequest parse_http_request(const char* data, size_t n);

}  // namespace xfeat::view
