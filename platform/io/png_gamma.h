// The gamma step libpng adds to OpenCV's PNG colour-to-grey conversion. When a PNG declares a
// non-linear encoding (an sRGB chunk, or gAMA far from 1.0), libpng averages the channels in
// linear light through lookup tables, which moves grey values by tens of levels; files without
// these chunks are converted on the stored values. This reproduces libpng 1.6 (floating-point
// build, as Debian's) for 8- and 16-bit samples, including the sBIT chunk's effect on 16-bit
// tables.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace xfeat::io {

class PngGrayGamma {
 public:
  // Reads IHDR, sBIT, sRGB and gAMA before the image data of a PNG file held in memory.
  PngGrayGamma(const uint8_t* png, size_t size);

  // False when libpng converts without gamma tables (the plain formulas of gray_conversion.h).
  bool active() const { return active_; }

  uint8_t to_gray(uint8_t r, uint8_t g, uint8_t b) const;     // 8-bit files
  uint8_t to_gray(uint16_t r, uint16_t g, uint16_t b) const;  // 16-bit files, 8-bit result

 private:
  void build_8bit_tables(long gamma, long screen);
  void build_16bit_tables(long gamma, long screen, int significant_bits);

  bool active_ = false;
  // 8-bit files: libpng's gamma_to_1, gamma_from_1, and gamma_table (used when r == g == b).
  uint8_t to_linear_[256];
  uint8_t from_linear_[256];
  uint8_t neutral_[256];
  // 16-bit files: the same three, indexed by sample >> shift_; neutral16_ is libpng's 16-to-8
  // table.
  int shift_ = 0;
  std::vector<uint16_t> to_linear16_, from_linear16_, neutral16_;
};

}  // namespace xfeat::io
