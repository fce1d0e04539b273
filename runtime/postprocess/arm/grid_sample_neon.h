// NEON variant of the descriptor sampler (aarch64 builds only; sample_bicubic_hwc in
// runtime/postprocess/grid_sample.h is the specification it is tested against, bit for bit).
#pragma once

namespace xfeat {

// Same contract and the same bits as sample_bicubic_hwc; 4 channels per q register.
void sample_bicubic_hwc__neon(const float* map, int channels, int w, int h, float gx, float gy, const float* zeros,
                              float* out);

}  // namespace xfeat
