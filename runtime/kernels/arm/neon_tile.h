// What the register tiles of the NEON convolution kernels (f32_conv*__neon_8x12.cc) share: up to 8
// output channels per tile (rows, one per packed weight lane: WeightLayout::kOutputBlocked8), the
// MR x NR accumulator tile with its bias start, multiply-add step, fused clamp and store, and the
// aliasing of rows past out_c. Internal to runtime/kernels/arm/; aarch64 only.
#pragma once

#include <arm_neon.h>

#include <cstddef>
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

}  // namespace xfeat::kernels::neon
