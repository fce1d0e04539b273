// `xfeat match --star`: semi-dense XFeat* matches (XFeatReference.match_star) between two image
// files, printed like the sparse matches, in each image's own pixels.
#pragma once

#include <string>

#include "xfeat/image_limits.h"

namespace xfeat::cli {

// Returns the exit code; errors are reported as "xfeat match: error: ...".
int star_match_images(const std::string& path0, const std::string& path1, const io::ImageLimits& limits,
                      bool json);

}  // namespace xfeat::cli
