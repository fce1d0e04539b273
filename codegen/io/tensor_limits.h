// Bounds every weight reader applies before allocating from sizes found in a file.
#pragma once

#include <cstdint>

namespace xfeat::codegen {

// Per tensor and storage, and per checkpoint in total. XFeat has ~1.5M elements, its largest tensor
// 262,144 (LighterGlue and the dense matcher are smaller): counts beyond 4M (16 MB of float32,
// 32 MB of float64) mean a forged or foreign file. Storage sizes are checked against this before
// any entry is inflated, so a forged size or a deflate bomb is refused without allocating it.
inline constexpr int64_t kMaxTensorElements = int64_t{1} << 22;

}  // namespace xfeat::codegen
