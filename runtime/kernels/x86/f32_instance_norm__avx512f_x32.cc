// Instance normalisation of whole planes (see f32_instance_norm__generic, the specification): the
// AVX-512 passes in the order the graph runs them when it splits a plane (kernels.h), so a split
// and an unsplit plane get the same bits.
#include "runtime/kernels/generic/kernels.h"
#include "runtime/kernels/x86/kernels_avx512.h"

namespace xfeat::kernels {

void f32_instance_norm__avx512f_x32(int c, int pixels, const float* in, float* out, float eps) {
  instance_norm_planes(c, pixels, in, out, eps, f32_instance_norm_partials__avx512f_x32,
                       f32_instance_norm_apply__avx512f_x32);
}

}  // namespace xfeat::kernels
