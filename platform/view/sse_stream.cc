#include "platform/view/sse_stream.h"

#include <cstring>

namespace xfeat::view {

bool append_sse_event(const char* name, const char* data, size_t n, uint8_t* out, size_t cap, size_t* size) {
  if (n > 0 && data[n - 1] == '\n') --n;
  if (std::memchr(data, '\n', n) || std::memchr(data, '\r', n)) return false;
  const size_t name_size = std::strlen(name);
  const size_t total = 7 + name_size + 7 + n + 2;  // "event: " NAME "\ndata: " LINE "\n\n"
  if (*size > cap || total > cap - *size) return false;
  uint8_t* p = out + *size;
  std::memcpy(p, "event: ", 7);
  std::memcpy(p + 7, name, name_size);
  std::memcpy(p + 7 + name_size, "\ndata: ", 7);
  std::memcpy(p + 14 + name_size, data, n);
  std::memcpy(p + 14 + name_size + n, "\n\n", 2);
  *size += total;
  return true;
}

}  // namespace xfeat::view
