// NEON part of the keypoint candidates' scan (aarch64 builds only; peak_candidates.cc).
#pragma once

namespace xfeat {

// From x, skips whole blocks of 16 pixels of `row` (w pixels) that are all at or below the
// threshold (or NaN): returns the start of the first block with a pixel above it, or the start of
// the last, partial block. 16 at a time in assembly: GCC's code for the block test, and the scalar
// compare-and-branch per pixel, estimate 2-3x slower on the A53 model.
int skip_blocks_below__neon(const float* row, int x, int w, float threshold);

}  // namespace xfeat
