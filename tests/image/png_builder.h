// Builds small PNG files byte by byte (stored, uncompressed deflate) so tests can make the PNG
// kinds stb_image_write cannot: 16-bit samples, extra chunks such as sRGB and gAMA.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace xfeat::testing {

class PngBuilder {
 public:
  // color_type: 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA (PNG numbering).
  PngBuilder(int width, int height, int bit_depth, int color_type)
      : width_(width), height_(height), bit_depth_(bit_depth), color_type_(color_type) {}

  // A chunk placed between IHDR and IDAT, e.g. add_chunk("sRGB", {0}).
  PngBuilder& add_chunk(const std::string& type, const std::vector<uint8_t>& data) {
    extra_.push_back({type, data});
    return *this;
  }

  // `rows`: height rows of raw sample bytes (big-endian for 16-bit), without filter bytes.
  std::vector<uint8_t> build(const std::vector<std::vector<uint8_t>>& rows) const {
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    std::vector<uint8_t> ihdr;
    put32(&ihdr, width_);
    put32(&ihdr, height_);
    ihdr.insert(ihdr.end(), {uint8_t(bit_depth_), uint8_t(color_type_), 0, 0, 0});
    append_chunk(&png, "IHDR", ihdr);
    for (const auto& c : extra_) append_chunk(&png, c.first, c.second);
    std::vector<uint8_t> raw;
    for (const auto& row : rows) {
      raw.push_back(0);  // filter type None
      raw.insert(raw.end(), row.begin(), row.end());
    }
    append_chunk(&png, "IDAT", zlib_stored(raw));
    append_chunk(&png, "IEND", {});
    return png;
  }

 private:
  static void put32(std::vector<uint8_t>* out, uint32_t v) {
    out->insert(out->end(), {uint8_t(v >> 24), uint8_t(v >> 16), uint8_t(v >> 8), uint8_t(v)});
  }

  static uint32_t crc32(const uint8_t* data, size_t size, uint32_t crc = 0) {
    crc = ~crc;
    for (size_t i = 0; i < size; ++i) {
      crc ^= data[i];
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
  }

  static void append_chunk(std::vector<uint8_t>* png, const std::string& type,
                           const std::vector<uint8_t>& data) {
    put32(png, static_cast<uint32_t>(data.size()));
    std::vector<uint8_t> body(type.begin(), type.end());
    body.insert(body.end(), data.begin(), data.end());
    png->insert(png->end(), body.begin(), body.end());
    put32(png, crc32(body.data(), body.size()));
  }

  // zlib stream of stored deflate blocks (no compression) with its Adler-32 trailer.
  static std::vector<uint8_t> zlib_stored(const std::vector<uint8_t>& raw) {
    std::vector<uint8_t> z = {0x78, 0x01};
    size_t at = 0;
    do {
      const size_t n = std::min<size_t>(raw.size() - at, 65535);
      const bool last = at + n == raw.size();
      z.insert(z.end(),
               {uint8_t(last ? 1 : 0), uint8_t(n), uint8_t(n >> 8), uint8_t(~n), uint8_t(~n >> 8)});
      z.insert(z.end(), raw.begin() + at, raw.begin() + at + n);
      at += n;
    } while (at < raw.size());
    uint32_t a = 1, b = 0;
    for (uint8_t v : raw) a = (a + v) % 65521, b = (b + a) % 65521;
    put32(&z, b << 16 | a);
    return z;
  }

  int width_, height_, bit_depth_, color_type_;
  std::vector<std::pair<std::string, std::vector<uint8_t>>> extra_;
};

}  // namespace xfeat::testing
