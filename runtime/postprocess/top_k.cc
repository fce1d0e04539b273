#include "runtime/postprocess/top_k.h"

#include <algorithm>
#include <cassert>

namespace xfeat {

int select_top_k(const float* scores, int n, int k, int* order) {
  assert(n >= 0 && (n == 0 || (scores && order)));
  if (n <= 0 || k <= 0) return 0;
  for (int i = 0; i < n; ++i) order[i] = i;
  const auto better = [scores](int a, int b) {
    return scores[a] > scores[b] || (scores[a] == scores[b] && a < b);
  };
  const int count = std::min(k, n);
  if (count < n) std::nth_element(order, order + count, order + n, better);
  std::sort(order, order + count, better);
  return count;
}

}  // namespace xfeat
