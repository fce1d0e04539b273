#include "platform/view/http_response.h"

#include <cstdio>
#include <cstring>

namespace xfeat::view {

const char* status_reason(int status) {
  switch (status) {
    case 200: return "OK";
    case 400: return "Bad Request";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 414: return "URI Too Long";
    case 431: return "Request Header Fields Too Large";
    case 503: return "Service Unavailable";
    default: return "Error";
  }
}

size_t format_response(int status, const char* content_type, long content_length, char* buf, size_t cap) {
  const bool error = status >= 400;
  char body[80] = "";
  if (error) {
    std::snprintf(body, sizeof body, "%d %s\n", status, status_reason(status));
    content_type = "text/plain; charset=utf-8";
    content_length = static_cast<long>(std::strlen(body));
  }
  char length[40] = "";
  if (content_length >= 0) std::snprintf(length, sizeof length, "Content-Length: %ld\r\n", content_length);
  const int n = std::snprintf(buf, cap,
                              "HTTP/1.1 %d %s\r\n"
                              "Content-Type: %s\r\n"
                              "%s"
                              "%s"
                              "Cache-Control: no-store\r\n"
                              "X-Content-Type-Options: nosniff\r\n"
                              "Connection: close\r\n"
                              "\r\n%s",
                              status, status_reason(status), content_type, length,
                              status == 405 ? "Allow: GET, HEAD\r\n" : "", body);
  return n > 0 && static_cast<size_t>(n) < cap ? static_cast<size_t>(n) : 0;
}

}  // namespace xfeat::view
