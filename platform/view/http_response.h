// Response heads of the live view's server. Every response closes its connection after the body
// (Connection: close): one request per connection keeps the server's state per client small.
#pragma once

#include <cstddef>

namespace xfeat::view {

const char* status_reason(int status);  // "Not Found" for 404, ...

// Writes "HTTP/1.1 STATUS REASON" and the headers into buf[0, cap), NUL-terminated; returns the
// length, or 0 when it does not fit. content_length < 0: a stream without a length. Error
// statuses (>= 400) get a short text body, appended here.
size_t format_response(int status, const char* content_type, long content_length, char* buf, size_t cap);

}  // namespace xfeat::view
