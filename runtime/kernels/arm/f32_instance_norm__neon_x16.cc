// Instance normalisation of whole planes (see f32_instance_norm__generic, the specification): the
// NEON passes in the order the graph runs them when it splits a plane (kernels.h), so a split and
// an unsplit plane get the same bits.
#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/generic/kernels.h"

namespace xfeat::kernels {

void f32_instance_norm__neon_x16(int c, int pixels, const float* in, float* out, float eps) {
  instance_norm_planes(c, pixels, in, out, eps, f32_instance_norm_partials__neon_x16, f32_instance_norm_apply__neon_x16);
}

}  // namespace xfeat::kernels
