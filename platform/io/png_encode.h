// PNG encoding through libpng (the --draw pictures and test fixtures).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "xfeat/status.h"

namespace xfeat::io {

// 8-bit PNG of `channels` (1 grey, 3 RGB) interleaved samples, rows packed, into *png. `name`
// only labels error messages.
Status encode_png(const uint8_t* samples, int width, int height, int channels,
                  const std::string& name, std::vector<uint8_t>* png);

}  // namespace xfeat::io
