// What the register tiles of the NEON convolution kernels (f32_conv*__neon_8x12.cc) share: up to 8
// output channels per tile (rows, one per packed weight lane: WeightLayout::kOutputBlocked8), the
// MR x NR accumulator tile with its bias start, multiply-add step, fused clamp and store, and the
// aliasing of rows past out_c. Internal to runtime/kernels/arm/; aarch64 only.
#pragma once

#include <arm_neon.h>

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

// Forces inlining where GCC would otherwise wait for its late inliner: on unroll() and its
// lambdas, and on Tile's members, so a tile is one flat body before GCC estimates branch
// probabilities, like the hand-written tiles it replaces (a call still there is predicted cold:
// a tile's clamp then moves out of line, one more branch per tile).
#define XFEAT_NEON_INLINE __attribute__((always_inline))

namespace xfeat::kernels::neon {

constexpr int kTileRows = 8;       // MR: output channels per tile = WeightLayout::kOutputBlocked8's block
constexpr int kMainTileCols = 12;  // NR of the main tiles: 8 x 12 outputs in 24 q registers
constexpr int kTileCols = 8;       // pixels of the 8x8 tail tiles

// Output row pointer of tile row j when only `valid` (1..8) rows of the block exist: rows past the
// last valid one alias it (XNNPACK's c1 = c0), so the store sequence has no branch per row. Their
// values differ from the valid row's (zero weights), so tiles store rows in descending order and
// the valid row's value is written last.
inline float* tile_row_ptr(float* block_out, size_t row_stride, int j, int valid) {
  return block_out + static_cast<size_t>(j < valid ? j : valid - 1) * row_stride;
}

// clamp(v, vmin, vmax) lane-wise: the fused activation ({0, inf} is ReLU).
inline float32x4_t clamp_f32x4(float32x4_t v, float32x4_t vmin, float32x4_t vmax) {
  return vminq_f32(vmaxq_f32(v, vmin), vmax);
}

// f(0), f(1), ..., f(N - 1) with each index a std::integral_constant: the loop is unrolled in the
// source, so lane arguments are immediates and the accumulator arrays below have only constant
// subscripts, which GCC's scalar replacement turns into registers (no stack array).
template <typename F, int... I>
XFEAT_NEON_INLINE inline void unroll(F&& f, std::integer_sequence<int, I...>) {
  (f(std::integral_constant<int, I>{}), ...);
}
template <int N, typename F>
XFEAT_NEON_INLINE inline void unroll(F&& f) {
  unroll(f, std::make_integer_sequence<int, N>{});
}

// An MR x NR register tile: MR output channels (4 or 8; lanes 0..MR-1 of the packed groups of 8)
// times NR pixels (a multiple of 4). vacc[j][i] is row j, columns 4i..4i+3 (XNNPACK's
// vacc<j>x<4i..4i+3>). One step multiplies a column of MR weights by a row of NR inputs: MR/4
// weight loads, NR/4 input loads, MR * NR/4 fmla by lane. The statement order of every member is
// that of the hand-written tiles it replaces, so GCC emits the same code for them.
template <int MR, int NR>
struct Tile {
  static_assert(MR % 4 == 0 && MR <= kTileRows && NR % 4 == 0, "rows and columns come in vectors of 4");
  static constexpr int kWeightVecs = MR / 4;  // q registers of one weight column
  static constexpr int kColVecs = NR / 4;     // q registers of one input row, and per tile row

  float32x4_t vacc[MR][kColVecs];

  // Every column of row j starts at bias[j].
  XFEAT_NEON_INLINE void set_bias(const float* bias) {
    float32x4_t vb[kWeightVecs];
    unroll<kWeightVecs>([&](auto r) XFEAT_NEON_INLINE { vb[r] = vld1q_f32(bias + 4 * r); });
    unroll<MR>([&](auto j) XFEAT_NEON_INLINE {
      constexpr int lane = j % 4;  // a named constant, so even -O0 passes an immediate
      const float32x4_t v = vdupq_laneq_f32(vb[j / 4], lane);
      unroll<kColVecs>([&](auto i) XFEAT_NEON_INLINE { vacc[j][i] = v; });
    });
  }

  // Continues partial sums: row j from c[j] + x.
  XFEAT_NEON_INLINE void load(float* const c[], size_t x) {
    unroll<MR>([&](auto j) XFEAT_NEON_INLINE {
      unroll<kColVecs>([&](auto i) XFEAT_NEON_INLINE { vacc[j][i] = vld1q_f32(c[j] + x + 4 * i); });
    });
  }

  // One step: the MR weights at w (a packed column) times the NR inputs at in.
  XFEAT_NEON_INLINE void fma(const float* w, const float* in) {
    float32x4_t va[kWeightVecs];
    unroll<kWeightVecs>([&](auto r) XFEAT_NEON_INLINE { va[r] = vld1q_f32(w + 4 * r); });
    fma(va, in);
  }

  // The same with the weights already in registers.
  XFEAT_NEON_INLINE void fma(const float32x4_t (&va)[kWeightVecs], const float* in) {
    float32x4_t vx[kColVecs];
    unroll<kColVecs>([&](auto i) XFEAT_NEON_INLINE { vx[i] = vld1q_f32(in + 4 * i); });
    unroll<MR>([&](auto j) XFEAT_NEON_INLINE {
      constexpr int lane = j % 4;
      unroll<kColVecs>([&](auto i) XFEAT_NEON_INLINE {
        vacc[j][i] = vfmaq_laneq_f32(vacc[j][i], vx[i], va[j / 4], lane);
      });
    });
  }

  // The fused activation. Call after the reduction loop: the two vectors would not fit beside it.
  XFEAT_NEON_INLINE void clamp(float out_min, float out_max) {
    const float32x4_t vmin = vdupq_n_f32(out_min);
    const float32x4_t vmax = vdupq_n_f32(out_max);
    unroll<MR>([&](auto j) XFEAT_NEON_INLINE {
      unroll<kColVecs>([&](auto i) XFEAT_NEON_INLINE { vacc[j][i] = clamp_f32x4(vacc[j][i], vmin, vmax); });
    });
  }

  // Row j to c[j] + x, in descending order: aliased rows past the valid ones (tile_row_ptr) are
  // overwritten by the valid row.
  XFEAT_NEON_INLINE void store(float* const c[], size_t x) const {
    unroll<MR>([&](auto jj) XFEAT_NEON_INLINE {
      constexpr int j = MR - 1 - jj;
      unroll<kColVecs>([&](auto i) XFEAT_NEON_INLINE { vst1q_f32(c[j] + x + 4 * i, vacc[j][i]); });
    });
  }
};

// The 8 x NR tiles (NR = 12, 8 or 4) of the three convolution kernels (f32_conv1x1, f32_conv3x3
// s1/s2 and the Winograd GEMM; 8 output channels x NR columns) in one asm statement each, the
// accumulators (row j in NR/4 registers, XFEAT_MT_ROWS<NR>) fixed from the start to the store, so
// GCC moves none of them. Why asm: GCC interleaves the loads with
// the fmla, and in the A53's in-order write-back anything that follows an fmla waits for it. Here a
// step's loads (the NR inputs with one ld1, the 8 weights with one ldp) and its pointer's add are
// grouped and go before the previous step's last 4 fmla (software pipelining: those read 2 of the
// step's registers), so their wait overlaps independent fmla. The fmla per accumulator and their
// order are those of Tile::fma, so the results are bit-identical. Three steps per iteration, 84
// instructions at NR = 12 (one QEMU translation block): 102 cycles per 72 fmla in llvm-mca's A53
// model, 117-124 with GCC's loops. The row pointers are operands, so the stores wait for no
// address load.
// Steps: first n3 iterations of three, step t at b[t] (all three advancing stride3 floats), then
// n1 single steps at b[0] (advancing stride1); the weight columns are 8 floats apart from w.
// Start: from bias (8 floats, every column of row j at bias[j]) or, with bias == nullptr, from
// c[j] + x (a later chunk's partial sums). End: clamped to [out_min, out_max] if clamp, row j
// stored to c[j] + x in descending order (aliased rows, tile_row_ptr).
struct MainTileSteps {
  const float* w;
  const float* b[3];
  size_t stride3, n3;
  size_t stride1, n1;
};

// Rows of the NR-wide tile: M(j, weight register of the row, its lane, the row's accumulators).
// Rows fill v8-v31 (NR = 12), v16-v31 (8) or v24-v31 (4), so the narrow tiles leave v8-v15 (the
// callee-saved halves) alone.
#define XFEAT_MT_ROWS12(M) \
  M(0, 0, 0, 8, 9, 10) M(1, 0, 1, 11, 12, 13) M(2, 0, 2, 14, 15, 16) M(3, 0, 3, 17, 18, 19) \
  M(4, 1, 0, 20, 21, 22) M(5, 1, 1, 23, 24, 25) M(6, 1, 2, 26, 27, 28) M(7, 1, 3, 29, 30, 31)
#define XFEAT_MT_ROWS12_DOWN(M) \
  M(7, 1, 3, 29, 30, 31) M(6, 1, 2, 26, 27, 28) M(5, 1, 1, 23, 24, 25) M(4, 1, 0, 20, 21, 22) \
  M(3, 0, 3, 17, 18, 19) M(2, 0, 2, 14, 15, 16) M(1, 0, 1, 11, 12, 13) M(0, 0, 0, 8, 9, 10)
#define XFEAT_MT_ROWS8(M) \
  M(0, 0, 0, 16, 17) M(1, 0, 1, 18, 19) M(2, 0, 2, 20, 21) M(3, 0, 3, 22, 23) \
  M(4, 1, 0, 24, 25) M(5, 1, 1, 26, 27) M(6, 1, 2, 28, 29) M(7, 1, 3, 30, 31)
#define XFEAT_MT_ROWS8_DOWN(M) \
  M(7, 1, 3, 30, 31) M(6, 1, 2, 28, 29) M(5, 1, 1, 26, 27) M(4, 1, 0, 24, 25) \
  M(3, 0, 3, 22, 23) M(2, 0, 2, 20, 21) M(1, 0, 1, 18, 19) M(0, 0, 0, 16, 17)
#define XFEAT_MT_ROWS4(M) \
  M(0, 0, 0, 24) M(1, 0, 1, 25) M(2, 0, 2, 26) M(3, 0, 3, 27) M(4, 1, 0, 28) M(5, 1, 1, 29) M(6, 1, 2, 30) M(7, 1, 3, 31)
#define XFEAT_MT_ROWS4_DOWN(M) \
  M(7, 1, 3, 31) M(6, 1, 2, 30) M(5, 1, 1, 29) M(4, 1, 0, 28) M(3, 0, 3, 27) M(2, 0, 2, 26) M(1, 0, 1, 25) M(0, 0, 0, 24)
#define XFEAT_MT_CLOBBERS12 \
  "v8", "v9", "v10", "v11", "v12", "v13", "v14", "v15", "v16", "v17", "v18", "v19", "v20", "v21", "v22", "v23", \
  XFEAT_MT_CLOBBERS8
#define XFEAT_MT_CLOBBERS8 "v16", "v17", "v18", "v19", "v20", "v21", "v22", "v23", XFEAT_MT_CLOBBERS4
#define XFEAT_MT_CLOBBERS4 "v24", "v25", "v26", "v27", "v28", "v29", "v30", "v31"
// M(p, q, a) for each accumulator a of a row; XFEAT_MT_LIST: "{va.4s, ...}".
#define XFEAT_MT_PICK(_1, _2, _3, N, ...) N
#define XFEAT_MT_EACH(M, p, q, ...) \
  XFEAT_MT_PICK(__VA_ARGS__, XFEAT_MT_EACH3, XFEAT_MT_EACH2, XFEAT_MT_EACH1, )(M, p, q, __VA_ARGS__)
#define XFEAT_MT_EACH1(M, p, q, a) M(p, q, a)
#define XFEAT_MT_EACH2(M, p, q, a, b) M(p, q, a) M(p, q, b)
#define XFEAT_MT_EACH3(M, p, q, a, b, c) M(p, q, a) M(p, q, b) M(p, q, c)
#define XFEAT_MT_V(a) "v" #a ".4s"
#define XFEAT_MT_LIST(...) "{" XFEAT_MT_PICK(__VA_ARGS__, XFEAT_MT_LIST3, XFEAT_MT_LIST2, XFEAT_MT_LIST1, )(__VA_ARGS__) "}"
#define XFEAT_MT_LIST1(a) XFEAT_MT_V(a)
#define XFEAT_MT_LIST2(a, b) XFEAT_MT_V(a) ", " XFEAT_MT_V(b)
#define XFEAT_MT_LIST3(a, b, c) XFEAT_MT_V(a) ", " XFEAT_MT_V(b) ", " XFEAT_MT_V(c)
#define XFEAT_MT_DUP1(r, lane, a) "dup v" #a ".4s, v" #r ".s[" #lane "]\n"
#define XFEAT_MT_DUP(j, r, lane, ...) XFEAT_MT_EACH(XFEAT_MT_DUP1, r, lane, __VA_ARGS__)
#define XFEAT_MT_LOAD(j, r, lane, ...) "ld1 " XFEAT_MT_LIST(__VA_ARGS__) ", [%[c" #j "]]\n"
#define XFEAT_MT_STORE(j, r, lane, ...) "st1 " XFEAT_MT_LIST(__VA_ARGS__) ", [%[c" #j "]]\n"
#define XFEAT_MT_BOUND1(op, bound, a) #op " v" #a ".4s, v" #a ".4s, v" #bound ".4s\n"
#define XFEAT_MT_CLAMP(j, r, lane, ...) \
  XFEAT_MT_EACH(XFEAT_MT_BOUND1, fmax, 0, __VA_ARGS__) XFEAT_MT_EACH(XFEAT_MT_BOUND1, fmin, 1, __VA_ARGS__)
// One step's fmla with weights in v<w0> (rows 0-3), v<w1> (rows 4-7) and inputs in v<x0..x2>
// (columns 0-3, 4-7, 8-11; the narrow tiles use the last NR/4 of them): EARLY all but rows 4-7 of
// the last column, which LATE does, so the next step's loads can go between the two (only v<w1>
// and v<x2> are still to be read, whatever NR).
#define XFEAT_MT_F(a, x, w, lane) "fmla v" #a ".4s, v" #x ".4s, v" #w ".s[" #lane "]\n"
#define XFEAT_MT_F3(a0, a1, a2, w, lane, x0, x1, x2) \
  XFEAT_MT_F(a0, x0, w, lane) XFEAT_MT_F(a1, x1, w, lane) XFEAT_MT_F(a2, x2, w, lane)
#define XFEAT_MT_F2(a0, a1, w, lane, x0, x1) XFEAT_MT_F(a0, x0, w, lane) XFEAT_MT_F(a1, x1, w, lane)
#define XFEAT_MT_EARLY12(w0, w1, x0, x1, x2)                                                               \
  XFEAT_MT_F3(8, 9, 10, w0, 0, x0, x1, x2) XFEAT_MT_F3(11, 12, 13, w0, 1, x0, x1, x2)                       \
  XFEAT_MT_F3(14, 15, 16, w0, 2, x0, x1, x2) XFEAT_MT_F3(17, 18, 19, w0, 3, x0, x1, x2)                     \
  XFEAT_MT_F2(20, 21, w1, 0, x0, x1) XFEAT_MT_F2(23, 24, w1, 1, x0, x1) XFEAT_MT_F2(26, 27, w1, 2, x0, x1) \
  XFEAT_MT_F2(29, 30, w1, 3, x0, x1)
#define XFEAT_MT_LATE12(w0, w1, x0, x1, x2) \
  XFEAT_MT_F(22, x2, w1, 0) XFEAT_MT_F(25, x2, w1, 1) XFEAT_MT_F(28, x2, w1, 2) XFEAT_MT_F(31, x2, w1, 3)
#define XFEAT_MT_EARLY8(w0, w1, x0, x1, x2)                                                                 \
  XFEAT_MT_F2(16, 17, w0, 0, x1, x2) XFEAT_MT_F2(18, 19, w0, 1, x1, x2) XFEAT_MT_F2(20, 21, w0, 2, x1, x2) \
  XFEAT_MT_F2(22, 23, w0, 3, x1, x2) XFEAT_MT_F(24, x1, w1, 0) XFEAT_MT_F(26, x1, w1, 1)                   \
  XFEAT_MT_F(28, x1, w1, 2) XFEAT_MT_F(30, x1, w1, 3)
#define XFEAT_MT_LATE8(w0, w1, x0, x1, x2) \
  XFEAT_MT_F(25, x2, w1, 0) XFEAT_MT_F(27, x2, w1, 1) XFEAT_MT_F(29, x2, w1, 2) XFEAT_MT_F(31, x2, w1, 3)
#define XFEAT_MT_EARLY4(w0, w1, x0, x1, x2) \
  XFEAT_MT_F(24, x2, w0, 0) XFEAT_MT_F(25, x2, w0, 1) XFEAT_MT_F(26, x2, w0, 2) XFEAT_MT_F(27, x2, w0, 3)
#define XFEAT_MT_LATE4(w0, w1, x0, x1, x2) \
  XFEAT_MT_F(28, x2, w1, 0) XFEAT_MT_F(29, x2, w1, 1) XFEAT_MT_F(30, x2, w1, 2) XFEAT_MT_F(31, x2, w1, 3)
// A step's loads: the NR inputs (one ld1) at pointer bp, then its pointer's add, weights at w +
// wofs bytes.
#define XFEAT_MT_XS12(x0, x1, x2) XFEAT_MT_LIST(x0, x1, x2)
#define XFEAT_MT_XS8(x0, x1, x2) XFEAT_MT_LIST(x1, x2)
#define XFEAT_MT_XS4(x0, x1, x2) XFEAT_MT_LIST(x2)
#define XFEAT_MT_LOADS(NR, bp, stride, wofs, w0, w1, x0, x1, x2)                                   \
  "ld1 " XFEAT_MT_XS##NR(x0, x1, x2) ", [%[" bp "]]\n ldp q" #w0 ", q" #w1 ", [%[w], #" #wofs "]\n" \
  "add %[" bp "], %[" bp "], %[" stride "]\n"
// The registers of the three steps of an iteration: each step's loads go to registers that the
// previous step's LATE does not read.
#define XFEAT_MT_A 3, 4, 0, 1, 2
#define XFEAT_MT_B 0, 1, 5, 6, 7
#define XFEAT_MT_C 0, 6, 3, 4, 5
#define XFEAT_MT_EXPAND(M, ...) M(__VA_ARGS__)
#define XFEAT_MT_EARLY(NR, S) XFEAT_MT_EXPAND(XFEAT_MT_EARLY##NR, S)
#define XFEAT_MT_LATE(NR, S) XFEAT_MT_EXPAND(XFEAT_MT_LATE##NR, S)
#define XFEAT_MT_STEP_LOADS(NR, bp, stride, wofs, S) XFEAT_MT_EXPAND(XFEAT_MT_LOADS, NR, bp, stride, wofs, S)
// The asm statement of the 8 x NR tile.
#define XFEAT_MT_ASM(NR)                                                                                          \
  asm volatile(                                                                                                   \
      "cbz %[bias], 1f\n"                                                                                         \
      "ldp q0, q1, [%[bias]]\n" XFEAT_MT_ROWS##NR(XFEAT_MT_DUP) "b 2f\n"                                          \
      "1:\n" XFEAT_MT_ROWS##NR(XFEAT_MT_LOAD)                                                                     \
      /* Three steps an iteration, software-pipelined: each step's loads go between the previous */              \
      /* step's EARLY and LATE; the last iteration (31) loads no next one. */                                     \
      "2:\n cbz %[n3], 4f\n"                                                                                      \
      XFEAT_MT_STEP_LOADS(NR, "b0", "stride3", 0, XFEAT_MT_A) "subs %[n3], %[n3], #1\n b.eq 31f\n"                \
      "3:\n"                                                                                                      \
      XFEAT_MT_EARLY(NR, XFEAT_MT_A) XFEAT_MT_STEP_LOADS(NR, "b1", "stride3", 32, XFEAT_MT_B)                     \
      XFEAT_MT_LATE(NR, XFEAT_MT_A)                                                                               \
      XFEAT_MT_EARLY(NR, XFEAT_MT_B) XFEAT_MT_STEP_LOADS(NR, "b2", "stride3", 64, XFEAT_MT_C)                     \
      XFEAT_MT_LATE(NR, XFEAT_MT_B)                                                                               \
      XFEAT_MT_EARLY(NR, XFEAT_MT_C) XFEAT_MT_STEP_LOADS(NR, "b0", "stride3", 96, XFEAT_MT_A)                     \
      "add %[w], %[w], #96\n subs %[n3], %[n3], #1\n"                                                             \
      XFEAT_MT_LATE(NR, XFEAT_MT_C)                                                                               \
      "b.ne 3b\n"                                                                                                 \
      "31:\n"                                                                                                     \
      XFEAT_MT_EARLY(NR, XFEAT_MT_A) XFEAT_MT_STEP_LOADS(NR, "b1", "stride3", 32, XFEAT_MT_B)                     \
      XFEAT_MT_LATE(NR, XFEAT_MT_A)                                                                               \
      XFEAT_MT_EARLY(NR, XFEAT_MT_B) XFEAT_MT_STEP_LOADS(NR, "b2", "stride3", 64, XFEAT_MT_C)                     \
      XFEAT_MT_LATE(NR, XFEAT_MT_B)                                                                               \
      XFEAT_MT_EARLY(NR, XFEAT_MT_C) XFEAT_MT_LATE(NR, XFEAT_MT_C)                                                \
      "add %[w], %[w], #96\n"                                                                                     \
      /* The last n1 steps, one an iteration. */                                                                  \
      "4:\n cbz %[n1], 6f\n"                                                                                      \
      "5:\n" XFEAT_MT_STEP_LOADS(NR, "b0", "stride1", 0, XFEAT_MT_A)                                              \
      "add %[w], %[w], #32\n subs %[n1], %[n1], #1\n"                                                             \
      XFEAT_MT_EARLY(NR, XFEAT_MT_A) XFEAT_MT_LATE(NR, XFEAT_MT_A)                                                \
      "b.ne 5b\n"                                                                                                 \
      "6:\n cbz %w[clamp], 7f\n"                                                                                  \
      "dup v0.4s, %w[lo]\n dup v1.4s, %w[hi]\n" XFEAT_MT_ROWS##NR##_DOWN(XFEAT_MT_CLAMP)                          \
      "7:\n" XFEAT_MT_ROWS##NR##_DOWN(XFEAT_MT_STORE)                                                             \
      : [w] "+&r"(s.w), [b0] "+&r"(b0), [b1] "+&r"(b1), [b2] "+&r"(b2), [n3] "+&r"(s.n3), [n1] "+&r"(s.n1)        \
      : [stride3] "r"(stride3), [stride1] "r"(stride1), [bias] "r"(bias),                                         \
        [clamp] "r"(static_cast<uint32_t>(clamp)), [lo] "r"(lo), [hi] "r"(hi), [c0] "r"(c[0] + x),                \
        [c1] "r"(c[1] + x), [c2] "r"(c[2] + x), [c3] "r"(c[3] + x), [c4] "r"(c[4] + x), [c5] "r"(c[5] + x),       \
        [c6] "r"(c[6] + x), [c7] "r"(c[7] + x)                                                                    \
      : "cc", "memory", "v0", "v1", "v2", "v3", "v4", "v5", "v6", "v7", XFEAT_MT_CLOBBERS##NR)

template <int NR>
XFEAT_NEON_INLINE inline void tile_8xn(MainTileSteps s, const float* bias, float* const c[kTileRows], size_t x,
                                       bool clamp, float out_min, float out_max) {
  static_assert(NR == 12 || NR == 8 || NR == 4, "the asm tiles are 4, 8 or 12 wide");
  uint32_t lo, hi;  // the clamp bounds' bits, broadcast by dup from a general register
  static_assert(sizeof(float) == sizeof(uint32_t), "binary32");
  __builtin_memcpy(&lo, &out_min, sizeof lo);
  __builtin_memcpy(&hi, &out_max, sizeof hi);
  const float* b0 = s.b[0];
  const float* b1 = s.b[1];
  const float* b2 = s.b[2];
  const size_t stride3 = s.stride3 * sizeof(float), stride1 = s.stride1 * sizeof(float);
  if constexpr (NR == 12) {
    XFEAT_MT_ASM(12);
  } else if constexpr (NR == 8) {
    XFEAT_MT_ASM(8);
  } else {
    XFEAT_MT_ASM(4);
  }
}

#undef XFEAT_MT_A
#undef XFEAT_MT_ASM
#undef XFEAT_MT_B
#undef XFEAT_MT_BOUND1
#undef XFEAT_MT_C
#undef XFEAT_MT_CLAMP
#undef XFEAT_MT_CLOBBERS12
#undef XFEAT_MT_CLOBBERS4
#undef XFEAT_MT_CLOBBERS8
#undef XFEAT_MT_DUP
#undef XFEAT_MT_DUP1
#undef XFEAT_MT_EACH
#undef XFEAT_MT_EACH1
#undef XFEAT_MT_EACH2
#undef XFEAT_MT_EACH3
#undef XFEAT_MT_EARLY
#undef XFEAT_MT_EARLY12
#undef XFEAT_MT_EARLY4
#undef XFEAT_MT_EARLY8
#undef XFEAT_MT_EXPAND
#undef XFEAT_MT_F
#undef XFEAT_MT_F2
#undef XFEAT_MT_F3
#undef XFEAT_MT_LATE
#undef XFEAT_MT_LATE12
#undef XFEAT_MT_LATE4
#undef XFEAT_MT_LATE8
#undef XFEAT_MT_LIST
#undef XFEAT_MT_LIST1
#undef XFEAT_MT_LIST2
#undef XFEAT_MT_LIST3
#undef XFEAT_MT_LOAD
#undef XFEAT_MT_LOADS
#undef XFEAT_MT_PICK
#undef XFEAT_MT_ROWS12
#undef XFEAT_MT_ROWS12_DOWN
#undef XFEAT_MT_ROWS4
#undef XFEAT_MT_ROWS4_DOWN
#undef XFEAT_MT_ROWS8
#undef XFEAT_MT_ROWS8_DOWN
#undef XFEAT_MT_STEP_LOADS
#undef XFEAT_MT_STORE
#undef XFEAT_MT_V
#undef XFEAT_MT_XS12
#undef XFEAT_MT_XS4
#undef XFEAT_MT_XS8

// k >= 1 consecutive steps from w and b (inputs b_stride floats apart) as tile_8xn's steps:
// three per iteration, then the last k % 3.
inline MainTileSteps consecutive_steps(const float* w, const float* b, size_t b_stride, int k) {
  const size_t n3 = static_cast<size_t>(k / 3);
  return MainTileSteps{w, {b, b + b_stride, b + 2 * b_stride}, 3 * b_stride, n3, b_stride, static_cast<size_t>(k % 3)};
}

}  // namespace xfeat::kernels::neon
