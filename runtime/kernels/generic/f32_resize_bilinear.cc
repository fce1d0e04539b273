// Bilinear resize, F.interpolate(mode="bilinear", align_corners=False) with an output size. The
// specification for every optimised resize_bilinear kernel.
//
// Layout: in is c x in_h x in_w, out is c x out_h x out_w. ATen's CPU upsample_bilinear2d
// (UpSample.h) takes the source-per-destination ratio as float(in) / out when no scale factor is
// given; the taps and the interpolation are those of f32_resize_bilinear_scaled (see there):
// src in double, weights and the two interpolation steps in float. Computing src in float
// instead moves 360->352 rows by up to 6e-5. ATen's AVX2 build fuses multiply-adds and, for one
// channel, accumulates in double; those differ from this by ~1 ulp.
#include "runtime/kernels/generic/kernels.h"

namespace xfeat::kernels {

void f32_resize_bilinear__generic(int c, int in_h, int in_w, const float* in, int out_h, int out_w,
                                  float* out, int row_begin, int row_end) {
  f32_resize_bilinear_scaled__generic(c, in_h, in_w, in, out_h, out_w, static_cast<float>(in_h) / out_h,
                                      static_cast<float>(in_w) / out_w, out, row_begin, row_end);
}

}  // namespace xfeat::kernels
