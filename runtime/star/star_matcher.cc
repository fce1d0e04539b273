#include "runtime/star/star_matcher.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace xfeat {
namespace {

constexpr float kSoftmaxTemperature = 3.0f;  // match_star: softmax(logits * 3)
constexpr int kGrid = 8;                     // the fine_matcher's 64 logits are an 8x8 grid
constexpr int kGridCenter = 4;               // offsets are (x - 4, y - 4)

}  // namespace

StarMatcher::StarMatcher(const FineMatcherDesc& fine_matcher, int capacity, ThreadPool* pool, float min_confidence)
    : mlp_(fine_matcher),
      pool_(pool ? *pool : own_pool_),
      capacity_(std::max(capacity, 0)),
      min_confidence_(min_confidence),
      mnn_(capacity_, &pool_),
      coarse_(capacity_),
      input_(static_cast<size_t>(kRefineRows) * fine_matcher.input_dim),
      ping_(static_cast<size_t>(kRefineRows) * fine_matcher.hidden_dim),
      pong_(static_cast<size_t>(kRefineRows) * fine_matcher.hidden_dim),
      logits_(static_cast<size_t>(kRefineRows) * fine_matcher.output_dim) {}

Status StarMatcher::match(const DenseFeatures& a, const DenseFeatures& b, StarMatches* out) {
  if (!out) return Status::error("StarMatcher::match: no output");
  out->count = 0;
  if (!mlp_.available || !mlp_.run)
    return Status::error("XFeat*: this build's weights have no fine_matcher (regenerate from xfeat.pt)");
  if (mlp_.input_dim != 2 * kDescriptorDim || mlp_.output_dim != kGrid * kGrid)
    return Status::error("XFeat*: fine_matcher is %d -> %d, expected %d -> %d", mlp_.input_dim, mlp_.output_dim,
                         2 * kDescriptorDim, kGrid * kGrid);
  if (a.count > a.capacity() || b.count > b.capacity())
    return Status::error("StarMatcher::match: point count exceeds its storage");
  if (out->capacity() < std::min(a.count, b.count))
    return Status::error("StarMatcher::match: output holds %d matches, up to %d possible", out->capacity(),
                         std::min(a.count, b.count));
  // Raw descriptors: match_star's MNN runs on the unnormalised dense features.
  Status s = mnn_.match(a.descriptors.data(), a.count, b.descriptors.data(), b.count, &coarse_);
  if (!s) return s;
  for (int first = 0; first < coarse_.count; first += kRefineRows)
    refine(a, b, first, std::min(kRefineRows, coarse_.count - first), out);
  return Status::ok();
}

void StarMatcher::refine(const DenseFeatures& a, const DenseFeatures& b, int first, int rows, StarMatches* out) {
  const int in_dim = mlp_.input_dim;
  for (int r = 0; r < rows; ++r) {
    const Match& m = coarse_.pairs[first + r];
    float* row = input_.data() + static_cast<size_t>(r) * in_dim;
    std::copy_n(a.descriptors.data() + static_cast<size_t>(m.i0) * kDescriptorDim, kDescriptorDim, row);
    std::copy_n(b.descriptors.data() + static_cast<size_t>(m.i1) * kDescriptorDim, kDescriptorDim,
                row + kDescriptorDim);
  }
  mlp_.run(rows, input_.data(), ping_.data(), pong_.data(), logits_.data(), pool_);

  for (int r = 0; r < rows; ++r) {
    const float* logit = logits_.data() + static_cast<size_t>(r) * mlp_.output_dim;
    // Softmax as torch's CPU kernel: exp(t - max), then times 1 / sum.
    float prob[kGrid * kGrid];
    float top = -INFINITY;
    for (int k = 0; k < kGrid * kGrid; ++k) {
      prob[k] = logit[k] * kSoftmaxTemperature;
      top = std::max(top, prob[k]);
    }
    float sum = 0.0f;
    for (int k = 0; k < kGrid * kGrid; ++k) {
      prob[k] = std::exp(prob[k] - top);
      sum += prob[k];
    }
    const float inv_sum = 1.0f / sum;
    float confidence = 0.0f, dx = 0.0f, dy = 0.0f;
    for (int k = 0; k < kGrid * kGrid; ++k) {
      const float p = prob[k] * inv_sum;
      confidence = std::max(confidence, p);
      dx += p * static_cast<float>(k % kGrid - kGridCenter);
      dy += p * static_cast<float>(k / kGrid - kGridCenter);
    }
    if (!(confidence > min_confidence_)) continue;
    const Match& m = coarse_.pairs[first + r];
    StarMatch& o = out->pairs[out->count++];
    const float step = a.inv_scale[m.i0];
    o.x0 = a.xy[2 * m.i0] + dx * step;
    o.y0 = a.xy[2 * m.i0 + 1] + dy * step;
    o.x1 = b.xy[2 * m.i1];
    o.y1 = b.xy[2 * m.i1 + 1];
    o.confidence = confidence;
    o.i0 = m.i0;
    o.i1 = m.i1;
  }
}

}  // namespace xfeat
