#include "platform/view/mjpeg_stream.h"

#include <cstdio>
#include <cstring>

namespace xfeat::view {

size_t format_mjpeg_part(const uint8_t* jpeg, size_t jpeg_size, uint8_t* out, size_t cap) {
  char head[kMjpegPartOverheadBytes];
  const int n = std::snprintf(head, sizeof head, "--xfeatframe\r\nContent-Type: image/jpeg\r\nContent-Length: %zu\r\n\r\n",
                              jpeg_size);
  const size_t total = static_cast<size_t>(n) + jpeg_size + 2;
  if (n <= 0 || total > cap) return 0;
  std::memcpy(out, head, static_cast<size_t>(n));
  std::memcpy(out + n, jpeg, jpeg_size);
  std::memcpy(out + n + jpeg_size, "\r\n", 2);
  return total;
}

}  // namespace xfeat::view
