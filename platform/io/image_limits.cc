#include "xfeat/image_limits.h"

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

}  // namespace xfeat::io
