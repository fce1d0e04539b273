// NEON Lucas–Kanade iterations: the generic kernel's loop (lk_iterate, lk_refine.h) with the
// window sums four pixels at a time over whole rows of vectors (lk_window_row), the bilinear
// sampling separable: each source row is blended horizontally once, u = (1 - ax) I[i] + ax I[i + 1]
// and centred, c = u - mean, and window row j is the vertical blend (1 - ay) c_j + ay c_j+1 of two
// of them, so a source row is loaded and blended once for the two window rows it belongs to. The
// last vector's pixels past the window get zero weights and bias: their sample is 0, out of every
// sum without a mask.
//
// The columns go in strips of two vectors (one for the last of an odd count), each strip's rows in
// inline assembly, a software pipeline whose steps issue loads, then FADD/FMUL, then FMLAs: the
// in-order A53's estimate lets no instruction complete before an earlier one, so every load or
// FADD after an FMLA waits for it, and GCC's scheduling of the same steps in intrinsics, which
// interleaves them, costs 1.9x the estimated cycles.
// Samples and sums round otherwise than the generic kernel's: tested against it within a tolerance
// (tests/kernels/neon_lk_test.cc).
#include <arm_neon.h>

#include <cassert>
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"

namespace xfeat::kernels {
namespace {

// Horizontal blend weights and bias (-mean) of one vector of a strip.
struct Horizontal {
  float32x4_t w0, w1, bias;
};

// The template's three row pointers.
struct TemplateRows {
  const float *values, *gx, *gy;
  TemplateRows at(ptrdiff_t offset) const { return {values + offset, gx + offset, gy + offset}; }
};

// The window's weights, stored once per window: the inner vectors' and the last one's horizontal
// weights, and the vertical ones.
struct WindowWeights {
  Horizontal inner, last;
  float32x4_t wy0, wy1;
};

// The window's running sums, in the order the strips load and store them (j of vectors a and b
// apart): in memory, as the strips' assembly uses every vector register.
struct StripSums {
  float32x4_t ja, jb, jj, ij, gx, gy;
};

// One step k of a strip's pipeline over its rows, in the order the in-order A53's estimate needs
// (no instruction completes before an earlier one, so a load or FADD after an FMLA waits for it):
// loads of source row k + 2 and (but in the _PRE steps that fill the pipeline) of template row
// k - 1; FADD/FMUL: p = wy0 c_k, c_k+1 = u_k+1 + bias, u' = w0 I, (but _PRE) j += v_k-1; FMLA: (but
// _PRE) the sums of v_k-1, u_k+2 = u' + w1 I[+1], v_k = p + wy1 c_k+1. Every operand comes from an
// earlier step or an earlier phase: none waits. v_k-1 is in Q, v_k goes to P, and the next step
// swaps them, so no register is moved.
// Registers, vector a (b): I v8 (v9), I[+1] v10 (v11), the template's v12 (v13), v14 (v15), v30
// (v31); u v0 (v1), c v2 (v3); w0, w1, bias v16-v18 (v19-v21); j v24 (v25). wy0, wy1 v22, v23;
// jj, ij, gx, gy v26-v29. Q and P: v4 (v5), v6 (v7) or the other way round.
#define LK_SRC_A "ldr q8, [%[src]]\n\tldur q10, [%[src], #4]\n\t"
#define LK_SRC_AB "ldp q8, q9, [%[src]]\n\tldur q10, [%[src], #4]\n\tldur q11, [%[src], #20]\n\t"
#define LK_TPL_A "ldr q12, [%[tv]]\n\tldr q14, [%[tgx]]\n\tldr q30, [%[tgy]]\n\t"
#define LK_TPL_AB "ldp q12, q13, [%[tv]]\n\tldp q14, q15, [%[tgx]]\n\tldp q30, q31, [%[tgy]]\n\t"
#define LK_NEXT_SRC "add %[src], %[src], %[stride]\n\t"
#define LK_NEXT_TPL \
  "add %[tv], %[tv], %[t_stride]\n\tadd %[tgx], %[tgx], %[t_stride]\n\tadd %[tgy], %[tgy], %[t_stride]\n\t"
#define LK_FADD(P, U, C, I, W0, BIAS) \
  "fmul " P ".4s, " C ".4s, v22.4s\n\tfadd " C ".4s, " U ".4s, " BIAS ".4s\n\tfmul " U ".4s, " I ".4s, " W0 ".4s\n\t"
#define LK_FADD_A(P) LK_FADD(P, "v0", "v2", "v8", "v16", "v18")
#define LK_FADD_B(P) LK_FADD(P, "v1", "v3", "v9", "v19", "v21")
#define LK_J(J, Q) "fadd " J ".4s, " J ".4s, " Q ".4s\n\t"
#define LK_SUMS(Q, T, GX, GY)                                                                                  \
  "fmla v26.4s, " Q ".4s, " Q ".4s\n\tfmla v27.4s, " T ".4s, " Q ".4s\n\tfmla v28.4s, " GX ".4s, " Q ".4s\n\t" \
  "fmla v29.4s, " GY ".4s, " Q ".4s\n\t"
#define LK_FMLA(U, I1, W1, P, C) "fmla " U ".4s, " I1 ".4s, " W1 ".4s\n\tfmla " P ".4s, " C ".4s, v23.4s\n\t"
#define LK_FMLA_A(P) LK_FMLA("v0", "v10", "v17", P, "v2")
#define LK_FMLA_B(P) LK_FMLA("v1", "v11", "v20", P, "v3")
// Steps of one vector (a) and of two (a, b); Q0/P0 vector a's, Q1/P1 vector b's.
#define LK_STEP_A_PRE(P0) LK_SRC_A LK_NEXT_SRC LK_FADD_A(P0) LK_FMLA_A(P0)
#define LK_STEP_A(Q0, P0, INT)                                                  \
  LK_SRC_A LK_TPL_A LK_NEXT_SRC LK_NEXT_TPL INT LK_FADD_A(P0) LK_J("v24", Q0) \
  LK_SUMS(Q0, "v12", "v14", "v30") LK_FMLA_A(P0)
#define LK_STEP_AB_PRE(P0, P1) LK_SRC_AB LK_NEXT_SRC LK_FADD_A(P0) LK_FADD_B(P1) LK_FMLA_A(P0) LK_FMLA_B(P1)
#define LK_STEP_AB(Q0, Q1, P0, P1, INT)                                                                         \
  LK_SRC_AB LK_TPL_AB LK_NEXT_SRC LK_NEXT_TPL INT LK_FADD_A(P0) LK_FADD_B(P1) LK_J("v24", Q0) LK_J("v25", Q1) \
  LK_SUMS(Q0, "v12", "v14", "v30") LK_FMLA_A(P0) LK_FMLA_B(P1) LK_SUMS(Q1, "v13", "v15", "v31")
// The pipeline over a strip's n (odd) window rows: steps -2..0 fill it (c_0, c_1 and v_0), step 1
// sums v_0, then pairs of steps; the last reads source row n + 2, within lk_required_pad.
#define LK_STRIP_ASM(PRE_A, PRE_B, STEP_A, STEP_B)                                                               \
  "ld1 {v16.4s, v17.4s, v18.4s}, [%[wa]]\n\t"                                                                 \
  "ld1 {v19.4s, v20.4s, v21.4s}, [%[wb]]\n\t"                                                                 \
  "ld1 {v22.4s, v23.4s}, [%[wy]]\n\t"                                                                         \
  "ld1 {v24.4s, v25.4s, v26.4s, v27.4s}, [%[sums]]\n\t"                                                     \
  "ldp q28, q29, [%[sums], #64]\n\t" PRE_A PRE_B PRE_A STEP_B("") "1:\n\t"                                      \
  STEP_A("subs %w[pairs], %w[pairs], #1\n\t")                                                                  \
  STEP_B("") "b.ne 1b\n\t"                                                                                      \
  "st1 {v24.4s, v25.4s, v26.4s, v27.4s}, [%[sums]]\n\t"                                                     \
  "stp q28, q29, [%[sums], #64]\n\t"
#define LK_PRE_A LK_STEP_A_PRE("v6")
#define LK_PRE_B LK_STEP_A_PRE("v4")
#define LK_A(INT) LK_STEP_A("v4", "v6", INT)
#define LK_B(INT) LK_STEP_A("v6", "v4", INT)
#define LK_PRE_AB LK_STEP_AB_PRE("v6", "v7")
#define LK_PRE_BA LK_STEP_AB_PRE("v4", "v5")
#define LK_AB(INT) LK_STEP_AB("v4", "v5", "v6", "v7", INT)
#define LK_BA(INT) LK_STEP_AB("v6", "v7", "v4", "v5", INT)

// Adds to `sums` those of a strip of V (1 or 2) vectors over the n window rows: source rows from
// `src`, the template's from `t`, vector a weighed by `a`, b by `b`.
template <int V>
inline void add_strip_sums(const Horizontal& a, const Horizontal& b, const WindowWeights& w, const float* src,
                           ptrdiff_t stride, TemplateRows t, ptrdiff_t t_stride, int n, StripSums* sums) {
  static_assert(V == 1 || V == 2, "strips of one or two vectors");
  const ptrdiff_t stride_bytes = stride * 4, t_stride_bytes = t_stride * 4;
  const float *wa = reinterpret_cast<const float*>(&a), *wb = reinterpret_cast<const float*>(&b);
  const float* wy = reinterpret_cast<const float*>(&w.wy0);
  int pairs = (n - 1) / 2;
  float* o = reinterpret_cast<float*>(sums);
  if constexpr (V == 2) {
    asm volatile(LK_STRIP_ASM(LK_PRE_AB, LK_PRE_BA, LK_AB, LK_BA)
                 : [src] "+r"(src), [tv] "+r"(t.values), [tgx] "+r"(t.gx), [tgy] "+r"(t.gy), [pairs] "+r"(pairs)
                 : [wa] "r"(wa), [wb] "r"(wb), [wy] "r"(wy), [sums] "r"(o), [stride] "r"(stride_bytes),
                   [t_stride] "r"(t_stride_bytes)
                 : "cc", "memory", "v0", "v1", "v2", "v3", "v4", "v5", "v6", "v7", "v8", "v9", "v10", "v11", "v12",
                   "v13", "v14", "v15", "v16", "v17", "v18", "v19", "v20", "v21", "v22", "v23", "v24", "v25", "v26",
                   "v27", "v28", "v29", "v30", "v31");
  } else {
    asm volatile(LK_STRIP_ASM(LK_PRE_A, LK_PRE_B, LK_A, LK_B)
                 : [src] "+r"(src), [tv] "+r"(t.values), [tgx] "+r"(t.gx), [tgy] "+r"(t.gy), [pairs] "+r"(pairs)
                 : [wa] "r"(wa), [wb] "r"(wb), [wy] "r"(wy), [sums] "r"(o), [stride] "r"(stride_bytes),
                   [t_stride] "r"(t_stride_bytes)
                 : "cc", "memory", "v0", "v2", "v4", "v6", "v8", "v10", "v12", "v14", "v16", "v17", "v18", "v19",
                   "v20", "v21", "v22", "v23", "v24", "v25", "v26", "v27", "v28", "v29", "v30");
  }
}

}  // namespace

void f32_lk_iterate__neon_x4(const LkPlane& cur, const LkTemplate& t, float guess_x, float guess_y,
                             const LkParams& params, LkResult* result) {
  assert(result != nullptr && t.half_window >= 1);
  assert(cur.pad >= lk_required_pad(t.half_window));
  const int n = lk_window_side(t.half_window), vectors = lk_window_row(t.half_window) / 4;
  const ptrdiff_t stride = cur.stride, t_stride = t.stride;
  // Lanes of the last vector of a row that lie inside the window (its padded columns, and the
  // two source rows past the window the pipeline reads, lie within lk_required_pad).
  const float lane_index[4] = {0, 1, 2, 3};
  const uint32x4_t last_mask =
      vcltq_f32(vld1q_f32(lane_index), vdupq_n_f32(static_cast<float>(n - 4 * (vectors - 1))));
  const auto masked = [&](float32x4_t v) {
    return vreinterpretq_f32_u32(vandq_u32(vreinterpretq_u32_f32(v), last_mask));
  };
  const float32x4_t neg_mean = vdupq_n_f32(-t.mean);
  const TemplateRows rows{t.values, t.gx, t.gy};
  lk_iterate(cur, t, guess_x, guess_y, params, [&](const LkBilinear& at) {
    const float* top_left = cur.data + at.top_left;
    // The separable weights: ax = w01 + w11, ay = w10 + w11.
    const float ax = at.w01 + at.w11, ay = at.w10 + at.w11;
    const Horizontal inner{vdupq_n_f32(1 - ax), vdupq_n_f32(ax), neg_mean};
    const WindowWeights w{inner, {masked(inner.w0), masked(inner.w1), masked(neg_mean)}, vdupq_n_f32(1 - ay),
                          vdupq_n_f32(ay)};
    const float32x4_t zero = vdupq_n_f32(0);
    StripSums p{zero, zero, zero, zero, zero, zero};
    int c = 0;
    for (; c + 2 <= vectors; c += 2)
      add_strip_sums<2>(w.inner, c + 2 == vectors ? w.last : w.inner, w, top_left + 4 * c, stride, rows.at(4 * c),
                        t_stride, n, &p);
    if (c < vectors) add_strip_sums<1>(w.last, w.last, w, top_left + 4 * c, stride, rows.at(4 * c), t_stride, n, &p);
    LkWindowSums sums;
    sums.j = vaddvq_f32(vaddq_f32(p.ja, p.jb)), sums.jj = vaddvq_f32(p.jj), sums.ij = vaddvq_f32(p.ij);
    sums.gxj = vaddvq_f32(p.gx), sums.gyj = vaddvq_f32(p.gy);
    return sums;
  }, result);
}

}  // namespace xfeat::kernels
