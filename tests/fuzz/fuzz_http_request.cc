// libFuzzer entry point for the live view's request parser and routes (platform/view): the only
// code that reads bytes from the network. The server never hands it more than its buffer
// (kMaxRequestBytes), so neither does this. Every result must be consistent: a complete request
// lies inside the input, an error carries one of the statuses the server sends.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "platform/view/http_request.h"
#include "platform/view/view_routes.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace xfeat::view;
  if (size > kMaxRequestBytes) size = kMaxRequestBytes;
  const char* text = reinterpret_cast<const char*>(data);
  const HttpRequest r = parse_http_request(text, size);
  if (r.state == ParseState::kError && r.status != 400 && r.status != 414 && r.status != 431) std::abort();
  if (r.state != ParseState::kComplete) return 0;
  const char* end = text + size;
  if (r.length > size || r.method != text || r.path < text || r.path + r.path_size > end || r.path[0] != '/' ||
      r.header_count > kMaxHeaderCount)
    std::abort();
  const RouteMatch m = find_route(r.method, r.method_size, r.path, r.path_size);
  if (m.status != 0 && m.status != 404 && m.status != 405) std::abort();
  return 0;
}
