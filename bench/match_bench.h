// `xfeat bench --match-only`: one global MNN matcher call (MnnMatcher::match) per timed frame,
// between the keypoints of two real frames, as numbers.
#pragma once

#include <string>

#include "cli/image_frame.h"
#include "xfeat/extractor.h"

namespace xfeat::cli {

// Extracts `frame0` and its partner once (`partner_path` if not empty, else frame0 shifted by a few
// pixels), then times `frames` match() calls of their features on the extractor's thread pool.
// Returns the exit code.
int match_bench(Extractor& extractor, const ImageFrame& frame0, const std::string& source,
                const std::string& partner_path, int frames, int warmup, bool json);

}  // namespace xfeat::cli
