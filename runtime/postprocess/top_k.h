// Top-k by score, in the order torch.argsort(-scores, stable=True)[:k] gives: descending score,
// equal scores by ascending index. The index tie-break makes the order total, so an unstable,
// non-allocating std::nth_element + std::sort reproduces the stable sort (std::stable_sort
// would allocate a buffer).
#pragma once

namespace xfeat {

// Writes the indices of the min(k, n) best of scores[0..n) to order[0..), best first, and
// returns that count. `order` must hold n ints (all of it is used as scratch). Scores must not
// be NaN (the comparison would not be a strict weak order).
int select_top_k(const float* scores, int n, int k, int* order);

}  // namespace xfeat
