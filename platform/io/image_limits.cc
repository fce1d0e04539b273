#include "platform/io/image_limits.h"

#include <cerrno>
#include <cstdlib>

namespace xfeat::io {

Status check_image_size(int64_t width, int64_t height, const ImageLimits& limits,
                        const std::string& name) {
  if (limits.max_pixels <= 0 || limits.max_pixels > kMaxImagePixels)
    return Status::error("%s: image pixel limit %lld outside 1..%lld", name.c_str(),
                         static_cast<long long>(limits.max_pixels),
                         static_cast<long long>(kMaxImagePixels));
  if (width <= 0 || height <= 0)
    return Status::error("%s: image size %lldx%lld is not positive", name.c_str(),
                         static_cast<long long>(width), static_cast<long long>(height));
  if (width > kMaxImageSide || height > kMaxImageSide || width > limits.max_pixels / height)
    return Status::error("%s: image size %lldx%lld exceeds the limit of %lld pixels "
                         "(at most %lld per side)",
                         name.c_str(), static_cast<long long>(width),
                         static_cast<long long>(height),
                         static_cast<long long>(limits.max_pixels),
                         static_cast<long long>(kMaxImageSide));
  return Status::ok();
}

Status parse_max_image_pixels(const char* text, int64_t* out) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text, &end, 10);
  if (end == text || *end != '\0' || errno != 0 || v <= 0 || v > kMaxImagePixels)
    return Status::error("--max-image-pixels must be an integer in 1..%lld, got '%s'",
                         static_cast<long long>(kMaxImagePixels), text);
  *out = v;
  return Status::ok();
}

}  // namespace xfeat::io
