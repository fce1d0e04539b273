// Keypoint heatmap from the 65 keypoint logits per 8x8 cell: softmax over the channels (max
// subtracted first so exp cannot overflow), the dustbin (channel 64) dropped, probability k of a
// cell written to pixel (y*8 + k/8, x*8 + k%8). The specification for every optimised
// softmax_heatmap8 kernel.
//
// Matches F.softmax(K, 1)[:, :64] then the reference's permute/reshape to (8h) x (8w). Each
// probability is exp(l - max) / sum, a division as in ATen; ATen's vectorised exp differs from
// std::exp by ~1 ulp.
#include "runtime/kernels/generic/kernels.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace xfeat::kernels {

void f32_softmax_heatmap8__generic(int h, int w, const float* logits, float* heat, int row_begin, int row_end) {
  constexpr int kCell = 8;
  constexpr int kBins = kCell * kCell;  // channel kBins is the "no keypoint" dustbin
  assert(h > 0 && w > 0);
  assert(logits != nullptr && heat != nullptr);
  assert(0 <= row_begin && row_begin <= row_end && row_end <= h);
  const size_t plane = static_cast<size_t>(h) * w;
  const int heat_w = w * kCell;
  for (int y = row_begin; y < row_end; ++y) {
    for (int x = 0; x < w; ++x) {
      const float* cell = logits + static_cast<size_t>(y) * w + x;  // channel k at cell[k * plane]
      float max_logit = cell[0];
      for (int k = 1; k <= kBins; ++k) max_logit = std::max(max_logit, cell[k * plane]);
      float e[kBins + 1];
      float sum = 0.0f;
      for (int k = 0; k <= kBins; ++k) {
        e[k] = std::exp(cell[k * plane] - max_logit);
        sum += e[k];
      }
      for (int k = 0; k < kBins; ++k) {
        heat[static_cast<size_t>(y * kCell + k / kCell) * heat_w + x * kCell + k % kCell] = e[k] / sum;
      }
    }
  }
}

}  // namespace xfeat::kernels
