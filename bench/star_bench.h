// `xfeat bench --star`: XFeat* time per frame pair (both frames' dense extraction at two scales,
// MNN and refinement), single thread, as numbers.
#pragma once

#include <string>

#include "cli/image_frame.h"

namespace xfeat::cli {

// `frame0` is the bench frame; the pair's second frame is `partner_path` if not empty, else
// frame0 shifted by a few pixels (so matching has realistic work). Returns the exit code.
int star_bench(const ImageFrame& frame0, const std::string& source, const std::string& partner_path, int pairs,
               int warmup, bool json);

}  // namespace xfeat::cli
