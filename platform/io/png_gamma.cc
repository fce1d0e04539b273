#include "platform/io/png_gamma.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "platform/io/gray_conversion.h"

namespace xfeat::io {
namespace {

// libpng's fixed point: gamma * 100000.
constexpr long kFixedOne = 100000;
constexpr long kSrgbGamma = 45455;      // PNG_GAMMA_sRGB_INVERSE
constexpr long kGammaThreshold = 5000;  // PNG_GAMMA_THRESHOLD_FIXED: closer to 1 is "linear"
constexpr int kMaxGamma8 = 11;          // PNG_MAX_GAMMA_8: 16-bit tables keep at most 11 bits
                                        // when the result is stripped to 8 bits

uint32_t be32(const uint8_t* p) {
  return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}

long to_fixed(double r) { return r <= 2147483647. && r >= -2147483648. ? static_cast<long>(r) : 0; }

// png_reciprocal, png_reciprocal2, png_product2 (floating-point versions).
long reciprocal(long a) { return to_fixed(std::floor(1e10 / a + .5)); }
long reciprocal2(long a, long b) {
  double r = 1e15 / a;
  r /= b;
  return to_fixed(std::floor(r + .5));
}
long product2(long a, long b) {
  double r = a * 1e-5;
  r *= b;
  return to_fixed(std::floor(r + .5));
}

bool significant(long gamma) {
  return gamma < kFixedOne - kGammaThreshold || gamma > kFixedOne + kGammaThreshold;
}

// png_build_8bit_table with png_gamma_8bit_correct.
void build_8bit_table(long gamma, uint8_t* table) {
  for (int i = 0; i < 256; ++i) {
    if (significant(gamma) && i > 0 && i < 255)
      table[i] = static_cast<uint8_t>(std::floor(255 * std::pow(i / 255., gamma * .00001) + .5));
    else
      table[i] = static_cast<uint8_t>(i);
  }
}

// png_build_16bit_table, flattened: entry k is for samples with k == sample >> shift.
std::vector<uint16_t> build_16bit_table(int shift, long gamma) {
  const unsigned max = (1u << (16 - shift)) - 1u;
  const unsigned max_by_2 = 1u << (15 - shift);
  const double fmax = 1. / max;
  std::vector<uint16_t> table(max + 1);
  for (unsigned k = 0; k <= max; ++k) {
    if (significant(gamma))
      table[k] =
          static_cast<uint16_t>(std::floor(65535. * std::pow(k * fmax, gamma * .00001) + .5));
    else
      table[k] = static_cast<uint16_t>(shift != 0 ? (k * 65535u + max_by_2) / max : k);
  }
  return table;
}

// png_gamma_16bit_correct.
unsigned gamma_16bit_correct(unsigned value, long gamma) {
  if (value > 0 && value < 65535)
    return static_cast<unsigned>(std::floor(65535 * std::pow(value / 65535., gamma * .00001) + .5));
  return value;
}

// png_build_16to8_table: each 8-bit output level i (as i * 257) covers the inputs up to the
// gamma-mapped boundary between i and i + 1.
std::vector<uint16_t> build_16to8_table(int shift, long gamma) {
  const unsigned max = (1u << (16 - shift)) - 1u;
  std::vector<uint16_t> table(max + 1);
  unsigned last = 0;
  for (unsigned i = 0; i < 255; ++i) {
    const unsigned out = i * 257u;
    unsigned bound = gamma_16bit_correct(out + 128u, gamma);
    bound = (bound * max + 32768u) / 65535u + 1u;
    while (last < bound && last <= max) table[last++] = static_cast<uint16_t>(out);
  }
  while (last <= max) table[last++] = 65535u;
  return table;
}

}  // namespace

PngGrayGamma::PngGrayGamma(const uint8_t* png, size_t size) {
  long gamma = 0;
  bool srgb = false;
  int bit_depth = 8, significant_bits = 0;
  size_t at = 8;  // after the signature
  while (at + 8 <= size) {
    const uint32_t length = be32(png + at);
    const uint8_t* type = png + at + 4;
    if (std::memcmp(type, "IDAT", 4) == 0 || length > size - at - 8) break;
    const uint8_t* data = png + at + 8;
    if (std::memcmp(type, "IHDR", 4) == 0 && length >= 9) bit_depth = data[8];
    if (std::memcmp(type, "sRGB", 4) == 0 && length == 1) srgb = true;
    if (std::memcmp(type, "gAMA", 4) == 0 && length == 4) {
      const long g = static_cast<long>(be32(data));
      if (g >= 16 && g <= 625000000) gamma = g;  // libpng ignores values outside this range
    }
    if (std::memcmp(type, "sBIT", 4) == 0 && length >= 3)  // colour: the largest of R, G, B
      significant_bits = std::max({data[0], data[1], data[2]});
    at += 12 + static_cast<size_t>(length);  // length, type, data, CRC
  }
  if (srgb) gamma = kSrgbGamma;
  if (gamma == 0) return;
  // png_init_read_transformations: with no screen gamma set, libpng assumes the screen inverts
  // the file gamma, and builds the tables whenever either is far from linear.
  const long screen = reciprocal(gamma);
  if (!significant(gamma) && !significant(screen)) return;
  active_ = true;
  if (bit_depth == 16)
    build_16bit_tables(gamma, screen, significant_bits);
  else
    build_8bit_tables(gamma, screen);
}

void PngGrayGamma::build_8bit_tables(long gamma, long screen) {
  build_8bit_table(reciprocal2(gamma, screen), neutral_);
  build_8bit_table(reciprocal(gamma), to_linear_);
  build_8bit_table(reciprocal(screen), from_linear_);
}

void PngGrayGamma::build_16bit_tables(long gamma, long screen, int significant_bits) {
  // png_build_gamma_table: low bits beyond sBIT are dropped, and at least 16 - 11 when the result
  // is stripped to 8 bits (OpenCV's png_set_strip_16).
  int shift = significant_bits > 0 && significant_bits < 16 ? 16 - significant_bits : 0;
  shift = std::min(std::max(shift, 16 - kMaxGamma8), 8);
  shift_ = shift;
  neutral16_ = build_16to8_table(shift, product2(gamma, screen));
  to_linear16_ = build_16bit_table(shift, reciprocal(gamma));
  from_linear16_ = build_16bit_table(shift, reciprocal(screen));
}

uint8_t PngGrayGamma::to_gray(uint8_t r, uint8_t g, uint8_t b) const {
  if (!active_) return rgb_to_gray_libpng8(r, g, b);
  if (r == g && r == b) return neutral_[r];
  const uint32_t linear =
      (to_linear_[r] * 9797u + to_linear_[g] * 19234u + to_linear_[b] * 3737u + 16384u) >> 15;
  return from_linear_[linear];
}

uint8_t PngGrayGamma::to_gray(uint16_t r, uint16_t g, uint16_t b) const {
  if (!active_ || to_linear16_.empty()) return rgb_to_gray_libpng16(r, g, b);
  if (r == g && r == b) return static_cast<uint8_t>(neutral16_[r >> shift_] >> 8);
  const uint32_t linear = (to_linear16_[r >> shift_] * 9797u + to_linear16_[g >> shift_] * 19234u +
                           to_linear16_[b >> shift_] * 3737u + 16384u) >>
                          15;
  return static_cast<uint8_t>(from_linear16_[linear >> shift_] >> 8);
}

}  // namespace xfeat::io
