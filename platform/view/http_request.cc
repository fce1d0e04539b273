#include "platform/view/http_request.h"

#include <strings.h>

#include <cstring>

namespace xfeat::view {
namespace {

// RFC 9110 token characters (methods and header names).
bool is_token_char(char c) {
  if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) return true;
  return c != '\0' && std::strchr("!#$%&'*+-.^_`|~", c) != nullptr;
}

// Visible ASCII: what a request target may hold (no spaces, no control or 8-bit bytes).
bool is_target_char(char c) { return c > ' ' && c < 0x7f; }

// Header values: visible ASCII, space, tab and obs-text; no other control bytes.
bool is_value_char(char c) {
  const unsigned char u = static_cast<unsigned char>(c);
  return u == '\t' || u >= ' ' ? u != 0x7f : false;
}

HttpRequest refuse(int status) {
  HttpRequest r;
  r.state = ParseState::kError;
  r.status = status;
  return r;
}

// The end of the line starting at `from`: index of its '\n', or n when it has not arrived.
size_t find_line_end(const char* data, size_t from, size_t n) {
  const void* lf = std::memchr(data + from, '\n', n - from);
  return lf ? static_cast<size_t>(static_cast<const char*>(lf) - data) : n;
}

// Line [begin, lf) without the CR before the LF. False for a CR elsewhere.
bool strip_cr(const char* data, size_t begin, size_t lf, size_t* end) {
  *end = lf > begin && data[lf - 1] == '\r' ? lf - 1 : lf;
  return std::memchr(data + begin, '\r', *end - begin) == nullptr;
}

// The request line data[0, end) (complete when `complete`, else a prefix of it).
HttpRequest parse_request_line(const char* data, size_t end, bool complete) {
  size_t i = 0;
  while (i < end && i < kMaxMethodBytes && is_token_char(data[i])) ++i;
  if (i == end) return complete || i >= kMaxMethodBytes ? refuse(400) : HttpRequest{};
  if (i == 0 || data[i] != ' ') return refuse(400);
  HttpRequest r;
  r.method = data;
  r.method_size = i;
  const size_t target = ++i;
  if (i == end) return complete ? refuse(400) : r;
  if (data[i] != '/') return refuse(400);  // origin form only: no absolute URIs, no '*'
  while (i < end && is_target_char(data[i])) ++i;
  if (i - target > kMaxRequestLineBytes) return refuse(414);
  if (i == end) return complete ? refuse(400) : r;
  if (data[i] != ' ') return refuse(400);
  const char* query = static_cast<const char*>(std::memchr(data + target, '?', i - target));
  r.path = data + target;
  r.path_size = query ? static_cast<size_t>(query - r.path) : i - target;
  ++i;
  static constexpr char kVersion[] = "HTTP/1.";
  const size_t version_size = sizeof kVersion - 1;
  const size_t have = end - i;
  if (std::memcmp(data + i, kVersion, have < version_size ? have : version_size) != 0) return refuse(400);
  if (!complete) return have <= version_size + 1 ? r : refuse(400);
  if (have != version_size + 1 || (data[end - 1] != '0' && data[end - 1] != '1')) return refuse(400);
  return r;
}

// A header line data[begin, end): `name: value`. Sets *has_body for a request that announces one.
bool valid_header(const char* data, size_t begin, size_t end, bool* has_body) {
  size_t i = begin;
  while (i < end && is_token_char(data[i])) ++i;
  if (i == begin || i == end || data[i] != ':') return false;  // also refuses obs-fold (leading space)
  const size_t name_size = i - begin;
  for (size_t v = i + 1; v < end; ++v)
    if (!is_value_char(data[v])) return false;
  static constexpr char kLength[] = "content-length";
  static constexpr char kEncoding[] = "transfer-encoding";
  auto named = [&](const char* name, size_t size) { return name_size == size && strncasecmp(data + begin, name, size) == 0; };
  if (named(kLength, sizeof kLength - 1)) {
    size_t v = i + 1;
    while (v < end && (data[v] == ' ' || data[v] == '\t')) ++v;
    const bool zero = v < end && data[v] == '0' && (v + 1 == end || data[v + 1] == ' ' || data[v + 1] == '\t');
    if (!zero) *has_body = true;
  }
  if (named(kEncoding, sizeof kEncoding - 1)) *has_body = true;
  return true;
}

}  // namespace

HttpRequest parse_http_request(const char* data, size_t n) {
  if (n > kMaxRequestBytes) return refuse(431);
  size_t lf = find_line_end(data, 0, n);
  size_t end = 0;
  if (lf == n) {
    // No line end yet: a request line that can no longer become valid is refused now.
    const size_t have = n > 0 && data[n - 1] == '\r' ? n - 1 : n;  // its CR may have come already
    HttpRequest prefix = parse_request_line(data, have, false);
    if (prefix.state == ParseState::kIncomplete && n >= kMaxRequestBytes) return refuse(414);
    return prefix;
  }
  if (!strip_cr(data, 0, lf, &end)) return refuse(400);
  HttpRequest r = parse_request_line(data, end, true);
  if (r.state == ParseState::kError) return r;
  bool has_body = false;
  for (size_t begin = lf + 1;; begin = lf + 1) {
    lf = find_line_end(data, begin, n);
    if (lf == n) {
      // Headers not finished: the buffer limit or the header count may already be exceeded.
      if (n >= kMaxRequestBytes || r.header_count > kMaxHeaderCount) return refuse(431);
      HttpRequest wait;
      return wait;
    }
    if (!strip_cr(data, begin, lf, &end)) return refuse(400);
    if (end == begin) break;  // the empty line: end of the headers
    if (++r.header_count > kMaxHeaderCount) return refuse(431);
    if (!valid_header(data, begin, end, &has_body)) return refuse(400);
  }
  if (has_body) return refuse(400);
  r.state = ParseState::kComplete;
  r.length = lf + 1;
  return r;
}

}  // namespace xfeat::view
