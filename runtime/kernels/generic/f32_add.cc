// Elementwise sum, out = a + b. The specification for every optimised add kernel. out may alias a
// or b (the skip connections add in place).
#include "runtime/kernels/generic/kernels.h"

#include <cassert>

namespace xfeat::kernels {

void f32_add__generic(size_t n, const float* a, const float* b, float* out) {
  assert(a != nullptr && b != nullptr && out != nullptr);
  for (size_t i = 0; i < n; ++i) out[i] = a[i] + b[i];
}

}  // namespace xfeat::kernels
