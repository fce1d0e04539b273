// Scharr gradients (see f32_scharr_gradients__generic, the specification), 8 pixels per step in
// inline assembly: the step's 16 loads first, then the differences, then the products. GCC's
// vectorisation of the generic loop interleaves them, and on the in-order A53 a load behind a
// long-latency multiply-add waits for it: 93 estimated cycles per 4 pixels there.
// The same operations per output as GCC's -ffp-contract=fast build of the generic kernel:
// g = fma(3, a, 10 * b), g = fma(3, c, g), g * (1 / 32) (a, b, c the three differences), so it
// agrees bit for bit with it on aarch64 (tests/kernels/neon_lk_test.cc).
#include <arm_neon.h>

#include <cassert>
#include <cmath>
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"

namespace xfeat::kernels {
namespace {

// One output, as the generic kernel's contracted code computes it.
inline float scharr(float a, float b, float c) { return std::fma(3.0f, c, std::fma(3.0f, a, 10.0f * b)) * (1.0f / 32); }

}  // namespace

void f32_scharr_gradients__neon_x8(int h, int w, const float* in, int stride, float* gx, float* gy) {
  assert(h >= 0 && w >= 0 && in != nullptr && gx != nullptr && gy != nullptr);
  const float32x4_t three = vdupq_n_f32(3.0f), ten = vdupq_n_f32(10.0f), scale = vdupq_n_f32(1.0f / 32);
  const int steps = w / 8;
  for (int y = 0; y < h; ++y) {
    const float* mid = in + static_cast<ptrdiff_t>(y) * stride;
    const float* up = mid - stride;
    const float* down = mid + stride;
    float* ox = gx + static_cast<ptrdiff_t>(y) * stride;
    float* oy = gy + static_cast<ptrdiff_t>(y) * stride;
    if (steps > 0) {
      const float *u = up, *m = mid, *d = down;
      float *px = ox, *py = oy;
      int n = steps;
      // Vectors a (columns x..x+3) and b (x+4..x+7). Loads: up[-1], up, up[+1] v0-v2 (v8-v10),
      // mid[-1], mid[+1] v3, v4 (v11, v12), down[-1], down, down[+1] v5-v7 (v13-v15). Differences:
      // gx's v16-v18 (v22-v24), gy's v19-v21 (v25-v27), the middle one scaled by 10 first.
      asm volatile(
          "1:\n"
          "ldur q0, [%[u], #-4]\n ldr q1, [%[u]]\n ldur q2, [%[u], #4]\n"
          "ldur q3, [%[m], #-4]\n ldur q4, [%[m], #4]\n"
          "ldur q5, [%[d], #-4]\n ldr q6, [%[d]]\n ldur q7, [%[d], #4]\n"
          "ldur q8, [%[u], #12]\n ldr q9, [%[u], #16]\n ldur q10, [%[u], #20]\n"
          "ldur q11, [%[m], #12]\n ldur q12, [%[m], #20]\n"
          "ldur q13, [%[d], #12]\n ldr q14, [%[d], #16]\n ldur q15, [%[d], #20]\n"
          "add %[u], %[u], #32\n add %[m], %[m], #32\n add %[d], %[d], #32\n"
          "fsub v16.4s, v2.4s, v0.4s\n fsub v17.4s, v4.4s, v3.4s\n fsub v18.4s, v7.4s, v5.4s\n"
          "fsub v19.4s, v5.4s, v0.4s\n fsub v20.4s, v6.4s, v1.4s\n fsub v21.4s, v7.4s, v2.4s\n"
          "fsub v22.4s, v10.4s, v8.4s\n fsub v23.4s, v12.4s, v11.4s\n fsub v24.4s, v15.4s, v13.4s\n"
          "fsub v25.4s, v13.4s, v8.4s\n fsub v26.4s, v14.4s, v9.4s\n fsub v27.4s, v15.4s, v10.4s\n"
          "fmul v17.4s, v17.4s, %[ten].4s\n fmul v20.4s, v20.4s, %[ten].4s\n"
          "fmul v23.4s, v23.4s, %[ten].4s\n fmul v26.4s, v26.4s, %[ten].4s\n"
          "fmla v17.4s, v16.4s, %[three].4s\n fmla v20.4s, v19.4s, %[three].4s\n"
          "fmla v23.4s, v22.4s, %[three].4s\n fmla v26.4s, v25.4s, %[three].4s\n"
          "fmla v17.4s, v18.4s, %[three].4s\n fmla v20.4s, v21.4s, %[three].4s\n"
          "fmla v23.4s, v24.4s, %[three].4s\n fmla v26.4s, v27.4s, %[three].4s\n"
          "fmul v17.4s, v17.4s, %[scale].4s\n fmul v20.4s, v20.4s, %[scale].4s\n"
          "fmul v23.4s, v23.4s, %[scale].4s\n fmul v26.4s, v26.4s, %[scale].4s\n"
          "subs %w[n], %w[n], #1\n"
          "stp q17, q23, [%[px]]\n stp q20, q26, [%[py]]\n"
          "add %[px], %[px], #32\n add %[py], %[py], #32\n"
          "b.ne 1b\n"
          : [u] "+r"(u), [m] "+r"(m), [d] "+r"(d), [px] "+r"(px), [py] "+r"(py), [n] "+r"(n)
          : [three] "w"(three), [ten] "w"(ten), [scale] "w"(scale)
          : "cc", "memory", "v0", "v1", "v2", "v3", "v4", "v5", "v6", "v7", "v8", "v9", "v10", "v11", "v12", "v13",
            "v14", "v15", "v16", "v17", "v18", "v19", "v20", "v21", "v22", "v23", "v24", "v25", "v26", "v27");
    }
    for (int x = 8 * steps; x < w; ++x) {
      ox[x] = scharr(up[x + 1] - up[x - 1], mid[x + 1] - mid[x - 1], down[x + 1] - down[x - 1]);
      oy[x] = scharr(down[x - 1] - up[x - 1], down[x] - up[x], down[x + 1] - up[x + 1]);
    }
  }
}

}  // namespace xfeat::kernels
