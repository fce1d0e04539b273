// The hostile image files of issue 14, made at run time (nothing large is committed): the inputs
// that broke stb_image, and headers that claim far more pixels than the file holds. Used by
// tests/image/test_hostile_images.cc and as fuzz seeds (tests/fuzz/seeds), so the fuzzers replay
// them under ASan+UBSan on every run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tests/image/jpeg_fixture.h"
#include "tests/image/png_builder.h"

namespace xfeat::testing {

// Offset of the first FF <marker> segment of a JPEG (its length field follows at +2), or 0.
inline size_t jpeg_segment(const std::vector<uint8_t>& jpeg, uint8_t marker) {
  for (size_t at = 2; at + 4 <= jpeg.size();) {
    if (jpeg[at] != 0xFF) return 0;
    if (jpeg[at + 1] == marker) return at;
    if (jpeg[at + 1] == 0xDA) return 0;  // image data follows: no more headers
    at += 2 + (size_t{jpeg[at + 2]} << 8 | jpeg[at + 3]);
  }
  return 0;
}

inline std::vector<uint8_t> small_jpeg() {
  std::vector<uint8_t> rgb(32 * 16 * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>(i * 7 % 256);
  return encode_jpeg(rgb.data(), 32, 16, 3, 90);
}

// stb_image wrote past its Huffman arrays: the first DHT's 16 code counts sum to 272 (> 256).
inline std::vector<uint8_t> jpeg_huffman_counts_past_256() {
  std::vector<uint8_t> jpeg = small_jpeg();
  const size_t dht = jpeg_segment(jpeg, 0xC4);
  for (int i = 0; i < 16; ++i) jpeg[dht + 5 + i] = 17;  // after FF C4, length, Tc/Th
  return jpeg;
}

// stb_image decoded from uninitialised heap: the scan names Huffman tables 3 (DC and AC) that no
// DHT defines.
inline std::vector<uint8_t> jpeg_scan_with_undefined_huffman_table() {
  std::vector<uint8_t> jpeg = small_jpeg();
  const size_t sos = jpeg_segment(jpeg, 0xDA);
  const int components = jpeg[sos + 4];
  for (int c = 0; c < components; ++c) jpeg[sos + 6 + 2 * c] = 0x33;  // Td/Ta of component c
  return jpeg;
}

// A JPEG whose frame header claims width x height (at most 65535 each).
inline std::vector<uint8_t> jpeg_claiming(int width, int height) {
  std::vector<uint8_t> jpeg = small_jpeg();
  const size_t sof = jpeg_segment(jpeg, 0xC0);
  jpeg[sof + 5] = static_cast<uint8_t>(height >> 8);
  jpeg[sof + 6] = static_cast<uint8_t>(height);
  jpeg[sof + 7] = static_cast<uint8_t>(width >> 8);
  jpeg[sof + 8] = static_cast<uint8_t>(width);
  return jpeg;
}

// stb_image read uninitialised stack memory: a 2-colour palette, pixels indexing 0, 1, 2, 200.
inline std::vector<uint8_t> png_palette_index_beyond_palette() {
  return PngBuilder(4, 1, 8, 3).add_chunk("PLTE", {10, 20, 30, 200, 150, 100}).build({{0, 1, 2, 200}});
}

// A PNG whose header claims width x height RGBA (16384 x 16384: 1 GB of samples, a 268 MB grey
// image) and whose image data holds only its first `rows` rows: a decoder that allocates from the
// header before checking it commits the whole image.
inline std::vector<uint8_t> png_claiming(int width, int height, int rows = 2) {
  const std::vector<std::vector<uint8_t>> data(rows, std::vector<uint8_t>(size_t(width) * 4, 0));
  return PngBuilder(width, height, 8, 6).build(data);
}

// The 119-byte PPM of issue 14: a header claiming width x height, then a few bytes.
inline std::vector<uint8_t> ppm_claiming(int width, int height, size_t file_size = 119) {
  const std::string header =
      "P6\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  std::vector<uint8_t> ppm(header.begin(), header.end());
  ppm.resize(file_size, 0x80);
  return ppm;
}

}  // namespace xfeat::testing
