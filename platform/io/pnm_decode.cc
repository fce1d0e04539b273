#include "platform/io/pnm_decode.h"

#include <climits>
#include <vector>

#include "platform/io/gray_conversion.h"

namespace xfeat::io {
namespace {

bool is_space(uint8_t c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}
bool is_digit(uint8_t c) { return c >= '0' && c <= '9'; }

// Reads a decimal number after whitespace and comments, then consumes the one delimiter byte after
// it (OpenCV's ReadNumber does; for the header's last number that byte separates the pixel data).
class NumberReader {
 public:
  NumberReader(const uint8_t* begin, const uint8_t* end) : p_(begin), end_(end) {}

  // On failure *why says what was wrong.
  bool next(int* value, const char** why) {
    for (;;) {
      if (p_ == end_) return *why = "unexpected end of file", false;
      if (*p_ == '#') {
        while (p_ != end_ && *p_ != '\n' && *p_ != '\r') ++p_;
      } else if (is_space(*p_)) {
        ++p_;
      } else if (is_digit(*p_)) {
        break;
      } else {
        return *why = "unexpected character where a number should be", false;
      }
    }
    long long v = 0;
    while (p_ != end_ && is_digit(*p_)) {
      v = v * 10 + (*p_++ - '0');
      if (v > INT_MAX) return *why = "number too large", false;
    }
    if (p_ != end_) ++p_;
    *value = static_cast<int>(v);
    return true;
  }

  const uint8_t* position() const { return p_; }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

}  // namespace

bool looks_like_pnm(const uint8_t* data, size_t size) {
  return size >= 3 && data[0] == 'P' && data[1] >= '1' && data[1] <= '6' && is_space(data[2]);
}

Status decode_pnm_gray(const uint8_t* data, size_t size, const std::string& name,
                       const ImageLimits& limits, image::GrayImage* out) {
  if (!looks_like_pnm(data, size)) return Status::error("%s: not a PGM/PPM file", name.c_str());
  const char kind = static_cast<char>(data[1]);
  if (kind == '1' || kind == '4')
    return Status::error("%s: PBM bitmaps (P%c) are not supported", name.c_str(), kind);
  const bool binary = kind >= '4';
  const int channels = (kind == '3' || kind == '6') ? 3 : 1;

  NumberReader header(data + 2, data + size);
  int width = 0, height = 0, maxval = 0;
  const char* why = nullptr;
  if (!header.next(&width, &why) || !header.next(&height, &why) || !header.next(&maxval, &why))
    return Status::error("%s: bad P%c header: %s", name.c_str(), kind, why);
  Status size_ok = check_image_size(width, height, limits, name);
  if (!size_ok) return size_ok;
  if (maxval <= 0 || maxval > 65535)
    return Status::error("%s: maxval %d outside 1..65535", name.c_str(), maxval);

  // Before allocating: the file must hold the samples its header promises (binary: 1 or 2 bytes
  // each; ASCII: at least one digit each, and a separator between two).
  const bool wide = maxval > 255;
  const size_t samples = static_cast<size_t>(width) * height * channels;
  const uint8_t* p = header.position();
  const size_t available = static_cast<size_t>(data + size - p);
  const size_t needed = binary ? samples * (wide ? 2 : 1) : 2 * samples - 1;
  if (available < needed)
    return Status::error("%s: truncated pixel data (%zu bytes for %zu samples of %dx%d)",
                         name.c_str(), available, samples, width, height);
  std::vector<uint8_t> sample8(samples);  // every sample reduced to 8 bits, OpenCV's way

  if (binary) {
    for (size_t i = 0; i < samples; ++i)
      sample8[i] = wide ? p[2 * i] : p[i];  // big-endian high byte
  } else {
    for (size_t i = 0; i < samples; ++i) {
      int v = 0;
      if (!header.next(&v, &why))
        return Status::error("%s: bad P%c sample %zu of %zu: %s", name.c_str(), kind, i, samples,
                             why);
      if (v > maxval) v = maxval;
      sample8[i] = static_cast<uint8_t>(wide ? v >> 8 : v * 255 / maxval);
    }
  }

  image::GrayImage img;
  img.width = width;
  img.height = height;
  if (channels == 1) {
    img.pixels = std::move(sample8);
  } else {
    img.pixels.resize(static_cast<size_t>(width) * height);
    for (size_t i = 0; i < img.pixels.size(); ++i)
      img.pixels[i] = rgb_to_gray_cvtcolor(sample8[3 * i], sample8[3 * i + 1], sample8[3 * i + 2]);
  }
  *out = std::move(img);
  return Status::ok();
}

}  // namespace xfeat::io
