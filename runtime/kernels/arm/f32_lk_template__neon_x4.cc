// NEON Lucas–Kanade template, as f32_lk_template__generic: the resampling and the window's sums
// in one pass, four pixels at a time over whole rows of vectors (lk_window_row), the pixels past
// the window zero, the sums in float lanes added up in double at the end. The resampling is
// separable: each source row of a plane blended horizontally once, h = (1 - ax) I[i] + ax I[i + 1],
// and window row j the vertical blend (1 - ay) h_j + ay h_j+1, so a source row is loaded and
// blended once for the two window rows it belongs to. One column of vectors at a time (a strip),
// its rows in inline assembly: a software pipeline whose steps issue loads, then FADD/FMUL, then
// FMLAs, for the in-order A53's estimate (add_window_sums). Differs from the generic kernel's
// samples and double sums by rounding: tested against it (tests/kernels/neon_lk_test.cc).
#include <arm_neon.h>

#include <cassert>
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"

namespace xfeat::kernels {
namespace {

inline float32x4_t and_mask(float32x4_t v, uint32x4_t mask) {
  return vreinterpretq_f32_u32(vandq_u32(vreinterpretq_u32_f32(v), mask));
}

// (v0 + v1) + (v2 + v3) in double, in vectors.
inline double sum_lanes(float32x4_t v) {
  return vaddvq_f64(vpaddq_f64(vcvt_f64_f32(vget_low_f32(v)), vcvt_high_f64_f32(v)));
}

// The running sums, in the order the strips load and store them: in memory, as the strips'
// assembly uses nearly every vector register.
struct Sums {
  float32x4_t a11, a12, a22, gx, gy, v, vv, gxv, gyv;
};

// A strip's weights, in the order add_window_sums loads them: horizontal w0 = 1 - ax, w1 = ax
// (zero in the lanes past the window), vertical wy0 = 1 - ay, wy1 = ay, and the shift the sums
// take the values relative to.
struct StripWeights {
  float32x4_t w0, w1, wy0, wy1, shift;
};

// One step k of a strip's pipeline over its rows, in the order the in-order A53's estimate needs
// (no instruction completes before an earlier one, so a load or FADD after an FMLA waits for it):
// per plane, loads of source row k + 2, I and I[+1], and (but in the _PRE steps that fill the
// pipeline) the stores of window row k - 1, q; FADD/FMUL: p = wy0 h_k, h' = w0 I, (but _PRE) the
// sums of q (its values shifted in place, once stored); FMLA: (but _PRE) the sums of q, h_k+2 = h'
// + w1 I[+1], v_k = p + wy1 h_k+1. Every operand comes from an earlier step or phase. h_k+1 is in
// X, h_k in Y, q in Q, v_k goes to P; the next step swaps X with Y and P with Q.
// Registers: per plane (values, gx, gy) X v0, v5, v10; Y v1, v6, v11; P and Q v2/v3, v7/v8,
// v12/v13; I v4, v9, v14; I[+1] v15, v30, v31. Sums v16-v24 (Sums' order); w0, w1, wy0, wy1, shift
// v25-v29.
#define LK_LOAD(I, PLANE) "ldr " I ", [%[" PLANE "]]\n\t"
#define LK_LOAD1(I, PLANE) "ldur " I ", [%[" PLANE "], #4]\n\tadd %[" PLANE "], %[" PLANE "], %[stride]\n\t"
#define LK_BLEND_FMUL(P, Y, I) "fmul " P ".4s, " Y ".4s, v27.4s\n\tfmul " Y ".4s, " I ".4s, v25.4s\n\t"
#define LK_BLEND_FMLA(P, X, Y, I1) "fmla " Y ".4s, " I1 ".4s, v26.4s\n\tfmla " P ".4s, " X ".4s, v28.4s\n\t"
#define LK_STEP(X0, Y0, P0, X1, Y1, P1, X2, Y2, P2, SUMS_STORE, SUMS_FADD, SUMS_FMLA, INT)                      \
  LK_LOAD("q4", "pv") LK_LOAD1("q15", "pv") LK_LOAD("q9", "px") LK_LOAD1("q30", "px") LK_LOAD("q14", "py") \
  LK_LOAD1("q31", "py") SUMS_STORE INT                                                                   \
  LK_BLEND_FMUL(P0, Y0, "v4") LK_BLEND_FMUL(P1, Y1, "v9") LK_BLEND_FMUL(P2, Y2, "v14") SUMS_FADD          \
  SUMS_FMLA LK_BLEND_FMLA(P0, X0, Y0, "v15") LK_BLEND_FMLA(P1, X1, Y1, "v30") LK_BLEND_FMLA(P2, X2, Y2, "v31")
// The sums of window row k - 1 (q: QV, QX, QY): its values stored before they are shifted in place.
#define LK_SUMS_STORE(QV, QX, QY)                                                                         \
  "str " QV ", [%[out]]\n\tstr " QX ", [%[out], %[plane]]\n\tstr " QY ", [%[out], %[plane2]]\n\t"         \
  "add %[out], %[out], %[row]\n\t"
#define LK_SUMS_FADD(V, X, Y) \
  "fsub " V ".4s, " V ".4s, v29.4s\n\tfadd v19.4s, v19.4s, " X ".4s\n\tfadd v20.4s, v20.4s, " Y ".4s\n\t" \
  "fadd v21.4s, v21.4s, " V ".4s\n\t"
#define LK_SUMS_FMLA(V, X, Y)                                                                                  \
  "fmla v16.4s, " X ".4s, " X ".4s\n\tfmla v17.4s, " X ".4s, " Y ".4s\n\tfmla v18.4s, " Y ".4s, " Y ".4s\n\t" \
  "fmla v22.4s, " V ".4s, " V ".4s\n\tfmla v23.4s, " X ".4s, " V ".4s\n\tfmla v24.4s, " Y ".4s, " V ".4s\n\t"
// Steps A (X, Y, P in their named registers) and B (swapped), without and with the sums of q.
#define LK_PRE_A LK_STEP("v0", "v1", "v2", "v5", "v6", "v7", "v10", "v11", "v12", "", "", "", "")
#define LK_PRE_B LK_STEP("v1", "v0", "v3", "v6", "v5", "v8", "v11", "v10", "v13", "", "", "", "")
#define LK_A(INT)                                                                                             \
  LK_STEP("v0", "v1", "v2", "v5", "v6", "v7", "v10", "v11", "v12", LK_SUMS_STORE("q3", "q8", "q13"),         \
          LK_SUMS_FADD("v3", "v8", "v13"), LK_SUMS_FMLA("v3", "v8", "v13"), INT)
#define LK_B(INT)                                                                                             \
  LK_STEP("v1", "v0", "v3", "v6", "v5", "v8", "v11", "v10", "v13", LK_SUMS_STORE("q2", "q7", "q12"),         \
          LK_SUMS_FADD("v2", "v7", "v12"), LK_SUMS_FMLA("v2", "v7", "v12"), INT)

// Resamples the window's columns of vectors (strips, `row` / 4 of them) of the n (odd) rows of the
// three planes (pv, px, py: their top-left pixel) into `out` (three arrays, rows `row` floats
// apart, n rows between arrays) and adds their sums to `sums`; the last strip is weighed by
// `last`, the others by `inner`. A strip's steps -2..0 fill its pipeline (h_0, h_1, v_0), step 1
// sums v_0, then pairs of steps; the last reads source row n + 2, within lk_required_pad. GCC's
// scheduling of the same steps in intrinsics interleaves loads and FMLAs, and costs 2.7x the
// estimated cycles.
inline void add_window_sums(const StripWeights& inner, const StripWeights& last, const float* pv, const float* px,
                            const float* py, ptrdiff_t stride, int n, int row, float* out, Sums* sums) {
  const ptrdiff_t stride_bytes = stride * 4, row_bytes = row * 4, plane = static_cast<ptrdiff_t>(n) * row_bytes;
  const ptrdiff_t plane2 = 2 * plane;
  const int pairs = (n - 1) / 2;
  int strips = row / 4, left;
  const float *wi = reinterpret_cast<const float*>(&inner), *wl = reinterpret_cast<const float*>(&last), *w;
  const float *v, *x, *y;
  float* o;
  float* s = reinterpret_cast<float*>(sums);
  asm volatile(
      "ld1 {v16.4s, v17.4s, v18.4s, v19.4s}, [%[s]]\n\t"
      "add %[w], %[s], #64\n\t"
      "ld1 {v20.4s, v21.4s, v22.4s, v23.4s}, [%[w]], #64\n\t"
      "ldr q24, [%[w]]\n\t"
      "2:\n\t"
      "cmp %w[strips], #1\n\t"
      "csel %[w], %[wl], %[wi], eq\n\t"
      "ld1 {v25.4s, v26.4s, v27.4s, v28.4s}, [%[w]], #64\n\t"
      "ldr q29, [%[w]]\n\t"
      "mov %[pv], %[pvb]\n\tmov %[px], %[pxb]\n\tmov %[py], %[pyb]\n\tmov %[out], %[outb]\n\t"
      "add %[pvb], %[pvb], #16\n\tadd %[pxb], %[pxb], #16\n\tadd %[pyb], %[pyb], #16\n\t"
      "add %[outb], %[outb], #16\n\tmov %w[left], %w[pairs]\n\t"
      LK_PRE_A LK_PRE_B LK_PRE_A LK_B("")
      "1:\n\t"
      LK_A("subs %w[left], %w[left], #1\n\t") LK_B("")
      "b.ne 1b\n\t"
      "subs %w[strips], %w[strips], #1\n\t"
      "b.ne 2b\n\t"
      "st1 {v16.4s, v17.4s, v18.4s, v19.4s}, [%[s]]\n\t"
      "add %[w], %[s], #64\n\t"
      "st1 {v20.4s, v21.4s, v22.4s, v23.4s}, [%[w]], #64\n\t"
      "str q24, [%[w]]\n\t"
      : [pv] "=&r"(v), [px] "=&r"(x), [py] "=&r"(y), [out] "=&r"(o), [left] "=&r"(left), [w] "=&r"(w),
        [pvb] "+r"(pv), [pxb] "+r"(px), [pyb] "+r"(py), [outb] "+r"(out), [strips] "+r"(strips)
      : [s] "r"(s), [pairs] "r"(pairs), [wi] "r"(wi), [wl] "r"(wl), [stride] "r"(stride_bytes), [row] "r"(row_bytes),
        [plane] "r"(plane), [plane2] "r"(plane2)
      : "cc", "memory", "v0", "v1", "v2", "v3", "v4", "v5", "v6", "v7", "v8", "v9", "v10", "v11", "v12", "v13",
        "v14", "v15", "v16", "v17", "v18", "v19", "v20", "v21", "v22", "v23", "v24", "v25", "v26", "v27", "v28",
        "v29", "v30", "v31");
}

}  // namespace

void f32_lk_template__neon_x4(const LkPlane& prev, float x, float y, int half_window, float* scratch,
                              LkTemplate* t) {
  assert(lk_in_view(prev, x, y));
  const int n = lk_window_side(half_window), row = lk_window_row(half_window);
  const float lane_index[4] = {0, 1, 2, 3};
  const uint32x4_t all = vdupq_n_u32(~0u);
  const uint32x4_t last = vcltq_f32(vld1q_f32(lane_index), vdupq_n_f32(static_cast<float>(n - (row - 4))));
  const LkBilinear b = lk_bilinear(prev, x, y, half_window);
  const bool in_place = lk_template_window(prev, b, half_window, scratch, t);
  const float *values = t->values, *gx = t->gx, *gy = t->gy;
  const ptrdiff_t stride = t->stride;
  // The centre pixel's value: the sums' shift (any value near the window's keeps their squares
  // from cancelling).
  const float* centre = prev.data + b.top_left + half_window * static_cast<ptrdiff_t>(prev.stride) + half_window;
  const float shift = in_place ? *centre
                               : (b.w00 * centre[0] + b.w01 * centre[1]) + (b.w10 * centre[prev.stride] +
                                                                             b.w11 * centre[prev.stride + 1]);
  const float32x4_t vshift = vdupq_n_f32(shift), zero = vdupq_n_f32(0);
  Sums sums{zero, zero, zero, zero, zero, zero, zero, zero, zero};
  if (in_place) {
    for (int j = 0; j < n; ++j) {
      const ptrdiff_t r = j * stride;
      for (int i = 0; i < row; i += 4) {
        const uint32x4_t mask = i + 4 == row ? last : all;
        const float32x4_t v = and_mask(vsubq_f32(vld1q_f32(values + r + i), vshift), mask);
        const float32x4_t dx = and_mask(vld1q_f32(gx + r + i), mask), dy = and_mask(vld1q_f32(gy + r + i), mask);
        sums.a11 = vfmaq_f32(sums.a11, dx, dx), sums.a12 = vfmaq_f32(sums.a12, dx, dy);
        sums.a22 = vfmaq_f32(sums.a22, dy, dy), sums.gx = vaddq_f32(sums.gx, dx), sums.gy = vaddq_f32(sums.gy, dy);
        sums.v = vaddq_f32(sums.v, v), sums.vv = vfmaq_f32(sums.vv, v, v);
        sums.gxv = vfmaq_f32(sums.gxv, dx, v), sums.gyv = vfmaq_f32(sums.gyv, dy, v);
      }
    }
  } else {  // resampled into scratch and summed in one pass, in strips of one vector
    const float ax = b.w01 + b.w11, ay = b.w10 + b.w11;
    const StripWeights inner{vdupq_n_f32(1 - ax), vdupq_n_f32(ax), vdupq_n_f32(1 - ay), vdupq_n_f32(ay), vshift};
    // The last vector: zero weights and shift past the window, so its lanes there are 0 (as the
    // generic kernel's) and out of every sum.
    const StripWeights w_last{and_mask(inner.w0, last), and_mask(inner.w1, last), inner.wy0, inner.wy1,
                              and_mask(vshift, last)};
    add_window_sums(inner, w_last, prev.data + b.top_left, prev.gx + b.top_left, prev.gy + b.top_left, prev.stride, n,
                    row, scratch, &sums);
  }
  LkTemplateSums s;
  s.a11 = sum_lanes(sums.a11), s.a12 = sum_lanes(sums.a12), s.a22 = sum_lanes(sums.a22);
  s.gx = sum_lanes(sums.gx), s.gy = sum_lanes(sums.gy), s.v = sum_lanes(sums.v), s.vv = sum_lanes(sums.vv);
  s.gxv = sum_lanes(sums.gxv), s.gyv = sum_lanes(sums.gyv);
  lk_template_from_sums(half_window, shift, s, t);
}

}  // namespace xfeat::kernels
