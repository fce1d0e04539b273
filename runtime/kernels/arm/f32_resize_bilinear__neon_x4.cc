// Bilinear resize to an output size (see f32_resize_bilinear__generic, the specification): the
// ratio form f32_resize_bilinear_scaled__neon_x4 with ratio = float(in) / out, as the generic
// kernel calls its own, so both are bit-exact with the generic ones (kernels_neon.h).
#include "runtime/kernels/arm/kernels_neon.h"

namespace xfeat::kernels {

void f32_resize_bilinear__neon_x4(int c, int in_h, int in_w, const float* in, int out_h, int out_w, float* out,
                                  int row_begin, int row_end) {
  f32_resize_bilinear_scaled__neon_x4(c, in_h, in_w, in, out_h, out_w, static_cast<float>(in_h) / out_h,
                                      static_cast<float>(in_w) / out_w, out, row_begin, row_end);
}

}  // namespace xfeat::kernels
