// libFuzzer entry point for the PGM/PPM decoder alone (P2, P3, P5, P6 headers and samples).
#include <cstddef>
#include <cstdint>

#include "platform/io/pnm_decode.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  xfeat::io::ImageLimits limits;
  limits.max_pixels = 1 << 22;
  xfeat::image::GrayImage out;
  (void)xfeat::io::decode_pnm_gray(data, size, "fuzz-input", limits, &out);
  return 0;
}
