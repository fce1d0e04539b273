// Bounds every weight reader applies before allocating from sizes found in a file.
#pragma once

#include <cstdint>

namespace xfeat::codegen {

// Per tensor, and per checkpoint in total. XFeat has ~1.5M elements, its largest tensor 262,144:
// counts beyond this mean a forged or foreign file.
inline constexpr int64_t kMaxTensorElements = int64_t{1} << 28;

}  // namespace xfeat::codegen
