// Logistic sigmoid, out = 1 / (1 + exp(-in)), as torch.sigmoid computes it. The specification for
// every optimised sigmoid kernel. out may alias in. For in < -88, exp(-in) overflows to +inf and
// the result is 0, as in torch.
#include "runtime/kernels/generic/kernels.h"

#include <cassert>
#include <cmath>

namespace xfeat::kernels {

void f32_sigmoid__generic(size_t n, const float* in, float* out) {
  assert(in != nullptr && out != nullptr);
  for (size_t i = 0; i < n; ++i) out[i] = 1.0f / (1.0f + std::exp(-in[i]));
}

}  // namespace xfeat::kernels
