// Keypoint candidates: the 5x5 non-maximum suppression of XFeat's detect_and_compute.
//
// A pixel is a candidate when heat > threshold and heat == max_pool2d(heat, 5, stride 1,
// padding 2) at that pixel (the pool pads with -inf, so the window is just clipped at the
// border). Equal neighbours are therefore all peaks: a plateau yields every pixel on it.
#pragma once

namespace xfeat {

// Side of the NMS window and its half-width (PyTorch's kernel_size 5, padding 2).
constexpr int kNmsWindow = 5;
constexpr int kNmsRadius = kNmsWindow / 2;

struct PeakCandidates {
  int stored = 0;  // pixel indices written (<= capacity)
  int found = 0;   // candidates in the heatmap; found > stored means the scratch was too small
};

// Scans rows [y_begin, y_end) of the w x h `heat` plane in row-major order (y, then x) and writes
// the pixel index y * w + x of each candidate to `pixel_index`, at most `capacity` of them. The
// windows reach into the rows around the range (clipped at the plane's border only), so ranges
// of rows find, together and in order, the candidates of one scan of the plane.
PeakCandidates find_peak_candidates(const float* heat, int w, int h, float threshold, int y_begin, int y_end,
                                    int* pixel_index, int capacity);

}  // namespace xfeat
