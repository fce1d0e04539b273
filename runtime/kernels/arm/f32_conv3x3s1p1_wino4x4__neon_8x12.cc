// 3x3 convolution, stride 1, zero padding 1, bias and clamp fused, by Winograd F(4x4, 3x3)
// (winograd_f4x4_3x3.h): NEON fp32 (ARMv8.0 AdvSIMD). Mirrors f32_conv3x3s1p1_wino4x4__generic,
// the specification: the same transforms in the same order, the reductions in ascending input
// channel; both are tested against the exact convolution with the Winograd bound
// (tests/kernels/winograd_test.cc).
//
// Layout: in is in_c x h x w, out is out_c x h x w (CHW); weights WeightLayout::kWinograd4x4Blocked8
// ([ceil(out_c/8)][36][in_c][8]), bias kOutputBlocked8; scratch winograd::scratch_floats(in_c).
//
// Tiles [tile_begin, tile_end) (winograd::tile_count: row-major from the top left) run in blocks of
// 12 from tile_begin (a block may span rows of tiles, so every block but the range's last fills the
// 8 x 12 register tile). Each tile's lane of the GEMM and the transforms is the same whatever block
// holds it, so any split into tile ranges (the threads') gives the same bits. Per block:
//  1. input transform, 4 tiles per vector: two ld4 per input row de-interleave the 6 columns of 4
//     tiles, read from the image where the 4 tiles are interior, else from a zero-padded stack
//     copy of their rows, and V = B^T (d B) goes to scratch as V[36][in_c][12] (in assembly, two
//     groups of 4 tiles at a time);
//  2. per block of 8 output channels and each of the 36 positions, the GEMM M = U V over the input
//     channels in an 8 x 12 register tile (neon_tile.h, tile_8xn<12>: per channel one 8-float
//     weight column, one 12-float V load, 24 fmla by lane), stored as M[36][8][12];
//  3. output transform Y = A^T (M A) per output channel, 4 tiles per vector, + bias, clamp; a 4x4
//     transpose turns it into each tile's 4 columns, stored where the image has them (in
//     assembly).
// Tails: a last block of 1-11 tiles runs 4-, 8- or 12-wide (the extra tiles repeat its last tile;
// their outputs are not stored); tiles sticking out of the image store only their pixels inside it.
#include <arm_neon.h>

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "runtime/kernels/arm/kernels_neon.h"
#include "runtime/kernels/arm/neon_tile.h"
#include "runtime/kernels/winograd_f4x4_3x3.h"

namespace xfeat::kernels {
namespace {

using winograd::kBlockChannels;
using winograd::kBlockTiles;
using winograd::kInputTile;
using winograd::kPositions;
using winograd::kTile;

static_assert(kBlockChannels == neon::kTileRows && kBlockTiles == neon::kMainTileCols,
              "a GEMM block is one 8 x 12 register tile");
// A block: up to 12 tiles in row-major tile order (it may span rows of tiles), and each tile's
// output position.
struct TileBlock {
  int tiles;                         // 1..12
  int tiles4;                        // rounded up to 4: the GEMM's width
  int oy[kBlockTiles], ox[kBlockTiles];  // top left output pixel of each tile
};

TileBlock make_block(int first, int count, int tiles_x) {
  TileBlock b;
  b.tiles = count;
  b.tiles4 = (count + 3) / 4 * 4;
  for (int i = 0; i < kBlockTiles; ++i) {
    const int t = first + std::min(i, count - 1);  // tiles past the block repeat the last one (not stored)
    b.oy[i] = t / tiles_x * kTile;
    b.ox[i] = t % tiles_x * kTile;
  }
  return b;
}

// line[i] = image row `src` (nullptr: all padding) at column x0 + i for i < floats (at most 20),
// zero outside 0..w-1: zeroed first, the inside part copied in vectors, so no column is tested on
// its own.
void fill_line(const float* src, int w, int x0, int floats, float* line) {
  for (int i = 0; i < floats; i += kTile) vst1q_f32(line + i, vdupq_n_f32(0.0f));
  if (src == nullptr) return;
  const int begin = std::max(-x0, 0), end = std::min(w - x0, floats);
  int i = begin;
  for (; i + kTile <= end; i += kTile) vst1q_f32(line + i, vld1q_f32(src + x0 + i));
  for (; i < end; ++i) line[i] = src[x0 + i];
}

// The panels of a run of n (1..3) consecutive tiles of one tile row, part of a group that spans
// tile rows: lo[i] = column x0 + i of the padded row (fill_line), hi[i] = column x0 + 4 + i, i < 4n.
void copy_run(const float* src, int w, int x0, int n, float* lo, float* hi) {
  const int floats = kTile * n;
  alignas(16) float line[kTile * 4 + kTile];
  fill_line(src, w, x0, floats + kTile, line);
  for (int i = 0; i < floats; i += kTile) {
    vst1q_f32(lo + i, vld1q_f32(line + i));
    vst1q_f32(hi + i, vld1q_f32(line + i + kTile));
  }
}

// The input transform of one group of 4 tiles of one channel (a job): row r of their 6x6 inputs
// has columns 0-3 of tile i at lo + r * row_bytes + 16i bytes (so one ld4 de-interleaves them) and
// columns 4-5 at hi_bytes further on (a second ld4); V[p] goes to v + p * in_c * 12. Interior
// groups read the image itself (row_bytes = w floats, hi 4 floats on); border groups read the
// zero-padded copy in an InputPanel. Row 6 is read too (the pipelined row pass loads one row
// ahead) and ignored.
struct InputJob {
  const float* lo;
  ptrdiff_t row_bytes, hi_bytes;
  float* v;
};

// A border group's rows, plus the ignored row 6. A group of one run of tiles holds the padded image
// row (fill_line: columns 4-5 of a tile are columns 0-1 of the next, 4 floats on, as in the
// image); one that spans tile rows holds lo then hi (copy_run per run).
struct InputPanel {
  float rows[kInputTile + 1][2 * kTile * 4];
};
constexpr ptrdiff_t kPanelRowBytes = sizeof(InputPanel::rows[0]);
constexpr ptrdiff_t kPanelHiBytes = kPanelRowBytes / 2;

// The 1-D input transform B^T d of winograd::input_transform_1d, the 4 tiles of a vector each a
// lane: d0..d5 in R(0)..R(5), o0..o5 out in R(0), R(13), R(8), R(10), R(11), R(9); v31 = 4, v15
// = 5. Every result is rounded as GCC rounds the template (its fused forms multiply by 2 or 4,
// which is exact): d[3] - d[1] doubled as a sum, the products by 5 alone.
#define XFEAT_WI01(R) "fmul " R(8) ", " R(2) ", v31.4s\n"   /* 4 d2 */
#define XFEAT_WI02(R) "fmul " R(9) ", " R(1) ", v31.4s\n"   /* 4 d1 */
#define XFEAT_WI03(R) "fsub " R(11) ", " R(4) ", " R(2) "\n" /* t34a = d4 - d2 */
#define XFEAT_WI04(R) "fsub " R(12) ", " R(3) ", " R(1) "\n" /* d3 - d1 */
#define XFEAT_WI05(R) "fmul " R(0) ", " R(0) ", v31.4s\n"   /* 4 d0 */
#define XFEAT_WI06(R) "fmul " R(2) ", " R(2) ", v15.4s\n"   /* 5 d2 */
#define XFEAT_WI07(R) "fmul " R(14) ", " R(3) ", v15.4s\n"  /* 5 d3 */
#define XFEAT_WI08(R) "fsub " R(8) ", " R(4) ", " R(8) "\n"  /* t12a = d4 - 4 d2 */
#define XFEAT_WI09(R) "fsub " R(10) ", " R(3) ", " R(9) "\n" /* t12b = d3 - 4 d1 */
#define XFEAT_WI10(R) "fadd " R(12) ", " R(12) ", " R(12) "\n" /* t34b */
#define XFEAT_WI11(R) "fsub " R(0) ", " R(0) ", " R(2) "\n"  /* 4 d0 - 5 d2 */
#define XFEAT_WI12(R) "fsub " R(9) ", " R(9) ", " R(14) "\n" /* 4 d1 - 5 d3 */
#define XFEAT_WI13(R) "fadd " R(13) ", " R(8) ", " R(10) "\n" /* o1 */
#define XFEAT_WI14(R) "fsub " R(8) ", " R(8) ", " R(10) "\n"  /* o2 */
#define XFEAT_WI15(R) "fadd " R(10) ", " R(11) ", " R(12) "\n" /* o3 */
#define XFEAT_WI16(R) "fsub " R(11) ", " R(11) ", " R(12) "\n" /* o4 */
#define XFEAT_WI17(R) "fadd " R(0) ", " R(0) ", " R(4) "\n"   /* o0 */
#define XFEAT_WI18(R) "fadd " R(9) ", " R(9) ", " R(5) "\n"   /* o5 */
#define XFEAT_WI_0_4(R) XFEAT_WI01(R) XFEAT_WI02(R) XFEAT_WI03(R) XFEAT_WI04(R)
#define XFEAT_WI_4_11(R) XFEAT_WI05(R) XFEAT_WI06(R) XFEAT_WI07(R) XFEAT_WI08(R) XFEAT_WI09(R) XFEAT_WI10(R) XFEAT_WI11(R)
#define XFEAT_WI_11_18(R) XFEAT_WI12(R) XFEAT_WI13(R) XFEAT_WI14(R) XFEAT_WI15(R) XFEAT_WI16(R) XFEAT_WI17(R) XFEAT_WI18(R)
#define XFEAT_WI_PAIR(I) I(XFEAT_RA) I(XFEAT_RB)
// Job a in v0-v14, job b in v16-v30.
#define XFEAT_RA(n) "v" #n ".4s"
#define XFEAT_RB(n) XFEAT_RB_##n
#define XFEAT_RB_0 "v16.4s"
#define XFEAT_RB_1 "v17.4s"
#define XFEAT_RB_2 "v18.4s"
#define XFEAT_RB_3 "v19.4s"
#define XFEAT_RB_4 "v20.4s"
#define XFEAT_RB_5 "v21.4s"
#define XFEAT_RB_8 "v24.4s"
#define XFEAT_RB_9 "v25.4s"
#define XFEAT_RB_10 "v26.4s"
#define XFEAT_RB_11 "v27.4s"
#define XFEAT_RB_12 "v28.4s"
#define XFEAT_RB_13 "v29.4s"
#define XFEAT_RB_14 "v30.4s"
// Row r of d B (o0..o5) to t[r][0..5] of job a (%[t]) or b (%[t] + 576).
#define XFEAT_WI_ROW_STORE_A "str q0, [%[t]]\n stp q13, q8, [%[t], #16]\n stp q10, q11, [%[t], #48]\n str q9, [%[t], #80]\n"
#define XFEAT_WI_ROW_STORE_B \
  "str q16, [%[t], #576]\n stp q29, q24, [%[t], #592]\n stp q26, q27, [%[t], #624]\n str q25, [%[t], #656]\n"

// V of two jobs (b may be a), in assembly: GCC's schedule puts the loads and stores behind the
// 6-cycle arithmetic, where the in-order A53 stalls on them. Row pass (d B, 6 rows into t on the
// stack), software-pipelined: while one job's row is transformed, the other's is loaded; a
// loop iteration (one row of both) is 55 instructions, 62 estimated cycles. Column pass (B^T of
// each column of t, into V): both jobs' column loaded, transformed interleaved and stored, 65.
void transform_input_pair(const InputJob& a, const InputJob& b, ptrdiff_t pos_bytes) {
  alignas(16) float t[2 * kPositions * 4];  // [job][row][col][4 tiles]
  const float* pa = a.lo;
  const float* ha = a.lo + a.hi_bytes / 4;
  const float* pb = b.lo;
  const float* hb = b.lo + b.hi_bytes / 4;
  float* tp = t;
  float* va = a.v;
  float* vb = b.v;
  int n;
  asm volatile(
      "fmov v31.4s, #4.0\n fmov v15.4s, #5.0\n mov %w[n], #6\n"
      "sub %[t], %[t], #96\n sub %[pb], %[pb], %[sb]\n sub %[hb], %[hb], %[sb]\n"
      "ld4 {v0.4s-v3.4s}, [%[pa]]\n ld4 {v4.4s-v7.4s}, [%[ha]]\n" XFEAT_WI_0_4(XFEAT_RA) "b 2f\n"
      // Row loop: a's row r transformed under b's loads, then b's under a's loads of row r + 1.
      "1:\n" XFEAT_WI_0_4(XFEAT_RA) XFEAT_WI_ROW_STORE_B
      "2:\n"
      "add %[t], %[t], #96\n add %[pa], %[pa], %[sa]\n add %[ha], %[ha], %[sa]\n"
      "add %[pb], %[pb], %[sb]\n add %[hb], %[hb], %[sb]\n subs %w[n], %w[n], #1\n"
      "ld4 {v16.4s-v19.4s}, [%[pb]]\n" XFEAT_WI_4_11(XFEAT_RA) "ld4 {v20.4s-v23.4s}, [%[hb]]\n"
      XFEAT_WI_11_18(XFEAT_RA)
      XFEAT_WI_0_4(XFEAT_RB) XFEAT_WI_ROW_STORE_A
      "ld4 {v0.4s-v3.4s}, [%[pa]]\n" XFEAT_WI_4_11(XFEAT_RB) "ld4 {v4.4s-v7.4s}, [%[ha]]\n"
      XFEAT_WI_11_18(XFEAT_RB)
      "b.ne 1b\n" XFEAT_WI_ROW_STORE_B
      // Column loop: column c of t (t[0..5][c]) of both jobs to V[6r + c].
      "sub %[t], %[t], #480\n mov %w[n], #6\n"
      "3:\n"
      "ldr q0, [%[t]]\n ldr q1, [%[t], #96]\n ldr q2, [%[t], #192]\n"
      "ldr q3, [%[t], #288]\n ldr q4, [%[t], #384]\n ldr q5, [%[t], #480]\n"
      "ldr q16, [%[t], #576]\n ldr q17, [%[t], #672]\n ldr q18, [%[t], #768]\n"
      "ldr q19, [%[t], #864]\n ldr q20, [%[t], #960]\n ldr q21, [%[t], #1056]\n"
      XFEAT_WI_PAIR(XFEAT_WI01) XFEAT_WI_PAIR(XFEAT_WI02) XFEAT_WI_PAIR(XFEAT_WI03) XFEAT_WI_PAIR(XFEAT_WI04)
      XFEAT_WI_PAIR(XFEAT_WI05) XFEAT_WI_PAIR(XFEAT_WI06) XFEAT_WI_PAIR(XFEAT_WI07) XFEAT_WI_PAIR(XFEAT_WI08)
      XFEAT_WI_PAIR(XFEAT_WI09) XFEAT_WI_PAIR(XFEAT_WI10) XFEAT_WI_PAIR(XFEAT_WI11) XFEAT_WI_PAIR(XFEAT_WI12)
      XFEAT_WI_PAIR(XFEAT_WI13) XFEAT_WI_PAIR(XFEAT_WI14) XFEAT_WI_PAIR(XFEAT_WI15) XFEAT_WI_PAIR(XFEAT_WI16)
      XFEAT_WI_PAIR(XFEAT_WI17) XFEAT_WI_PAIR(XFEAT_WI18)
      "str q0, [%[va]]\n str q13, [%[va], %[p6]]\n str q8, [%[va], %[p12]]\n"
      "str q10, [%[va], %[p18]]\n str q11, [%[va], %[p24]]\n str q9, [%[va], %[p30]]\n"
      "str q16, [%[vb]]\n str q29, [%[vb], %[p6]]\n str q24, [%[vb], %[p12]]\n"
      "str q26, [%[vb], %[p18]]\n str q27, [%[vb], %[p24]]\n str q25, [%[vb], %[p30]]\n"
      "add %[t], %[t], #16\n add %[va], %[va], %[ps]\n add %[vb], %[vb], %[ps]\n"
      "subs %w[n], %w[n], #1\n b.ne 3b\n"
      : [pa] "+r"(pa), [ha] "+r"(ha), [pb] "+r"(pb), [hb] "+r"(hb), [t] "+r"(tp), [va] "+r"(va), [vb] "+r"(vb),
        [n] "=&r"(n)
      : [sa] "r"(a.row_bytes), [sb] "r"(b.row_bytes), [ps] "r"(pos_bytes), [p6] "r"(6 * pos_bytes),
        [p12] "r"(12 * pos_bytes), [p18] "r"(18 * pos_bytes), [p24] "r"(24 * pos_bytes), [p30] "r"(30 * pos_bytes)
      : "cc", "memory", "v0", "v1", "v2", "v3", "v4", "v5", "v6", "v7", "v8", "v9", "v10", "v11", "v12", "v13",
        "v14", "v15", "v16", "v17", "v18", "v19", "v20", "v21", "v22", "v23", "v24", "v25", "v26", "v27", "v28",
        "v29", "v30", "v31");
}

#undef XFEAT_WI01
#undef XFEAT_WI02
#undef XFEAT_WI03
#undef XFEAT_WI04
#undef XFEAT_WI05
#undef XFEAT_WI06
#undef XFEAT_WI07
#undef XFEAT_WI08
#undef XFEAT_WI09
#undef XFEAT_WI10
#undef XFEAT_WI11
#undef XFEAT_WI12
#undef XFEAT_WI13
#undef XFEAT_WI14
#undef XFEAT_WI15
#undef XFEAT_WI16
#undef XFEAT_WI17
#undef XFEAT_WI18
#undef XFEAT_WI_0_4
#undef XFEAT_WI_4_11
#undef XFEAT_WI_11_18
#undef XFEAT_WI_PAIR
#undef XFEAT_RA
#undef XFEAT_RB
#undef XFEAT_RB_0
#undef XFEAT_RB_1
#undef XFEAT_RB_2
#undef XFEAT_RB_3
#undef XFEAT_RB_4
#undef XFEAT_RB_5
#undef XFEAT_RB_8
#undef XFEAT_RB_9
#undef XFEAT_RB_10
#undef XFEAT_RB_11
#undef XFEAT_RB_12
#undef XFEAT_RB_13
#undef XFEAT_RB_14
#undef XFEAT_WI_ROW_STORE_A
#undef XFEAT_WI_ROW_STORE_B

// V[36][in_c][12] of the block's tiles: per channel, each group of 4 tiles is a job, run two at a
// time (consecutive jobs, across channels). A group reads the image directly when its tiles are
// consecutive in one tile row and their 6 rows (and the ignored row 6) and columns -1..18 from the
// first tile's lie inside the image; else its rows are copied into a zero-padded panel
// (InputPanel).
void transform_input(int in_c, int h, int w, const float* in, const TileBlock& b, float* v) {
  const size_t plane = static_cast<size_t>(h) * w;
  const int groups = b.tiles4 / 4;
  bool direct[kBlockTiles / 4];
  int runs[kBlockTiles / 4];  // runs of consecutive tiles of one tile row in the group
  for (int g = 0; g < groups; ++g) {
    const int i0 = 4 * g;
    runs[g] = 1;
    for (int i = i0 + 1; i < i0 + 4; ++i) runs[g] += b.oy[i] != b.oy[i - 1] || b.ox[i] != b.ox[i - 1] + kTile;
    direct[g] = runs[g] == 1 && b.oy[i0] >= 1 && b.oy[i0] + 5 < h && b.ox[i0] >= 1 && b.ox[i0] + 18 < w;
  }
  alignas(16) InputPanel panels[2];  // two jobs in flight
  for (InputPanel& p : panels) std::fill(p.rows[kInputTile], p.rows[kInputTile] + 2 * kTile * 4, 0.0f);
  const ptrdiff_t pos_bytes = static_cast<ptrdiff_t>(in_c) * kBlockTiles * sizeof(float);
  InputJob pending{};
  bool has_pending = false;
  int slot = 0;
  for (int ic = 0; ic < in_c; ++ic) {
    const float* src = in + ic * plane;
    for (int g = 0; g < groups; ++g) {
      const int i0 = 4 * g;
      InputJob job;
      job.v = v + static_cast<size_t>(ic) * kBlockTiles + i0;
      if (direct[g]) {
        job.lo = src + static_cast<size_t>(b.oy[i0] - 1) * w + b.ox[i0] - 1;
        job.row_bytes = static_cast<ptrdiff_t>(w) * sizeof(float);
        job.hi_bytes = kTile * sizeof(float);
      } else {
        InputPanel& p = panels[slot];
        slot ^= 1;
        if (runs[g] == 1) {
          for (int r = 0; r < kInputTile; ++r) {
            const int y = b.oy[i0] - 1 + r;
            fill_line(y >= 0 && y < h ? src + static_cast<size_t>(y) * w : nullptr, w, b.ox[i0] - 1,
                      kTile * 4 + kTile, p.rows[r]);
          }
        } else {
          for (int i = i0; i < i0 + 4;) {
            int n = 1;  // tiles of this run: same tile row, consecutive
            while (i + n < i0 + 4 && b.oy[i + n] == b.oy[i] && b.ox[i + n] == b.ox[i] + n * kTile) ++n;
            for (int r = 0; r < kInputTile; ++r) {
              const int y = b.oy[i] - 1 + r;
              const float* row = y >= 0 && y < h ? src + static_cast<size_t>(y) * w : nullptr;
              float* lo = p.rows[r] + kTile * (i - i0);
              copy_run(row, w, b.ox[i] - 1, n, lo, lo + kPanelHiBytes / sizeof(float));
            }
            i += n;
          }
        }
        job.lo = p.rows[0];
        job.row_bytes = kPanelRowBytes;
        job.hi_bytes = runs[g] == 1 ? kTile * sizeof(float) : kPanelHiBytes;
      }
      if (has_pending) {
        transform_input_pair(pending, job, pos_bytes);
        has_pending = false;
      } else {
        pending = job;
        has_pending = true;
      }
    }
  }
  if (has_pending) transform_input_pair(pending, pending, pos_bytes);
}

// M[p][8][12] = sum over ic of U[p][ic][8] x V[p][ic][NR] for the 8 output channels at `u`.
// Not inlined: the asm tile clobbers every vector register.
template <int NR>
__attribute__((noinline)) void multiply(int in_c, const float* u, const float* v, float* m) {
  static const float kZero[kBlockChannels] = {};
  for (int p = 0; p < kPositions; ++p) {
    const float* up = u + static_cast<size_t>(p) * in_c * kBlockChannels;
    const float* vp = v + static_cast<size_t>(p) * in_c * kBlockTiles;
    float* c[kBlockChannels];
    for (int j = 0; j < kBlockChannels; ++j) c[j] = m + (p * kBlockChannels + j) * kBlockTiles;
    if constexpr (NR == kBlockTiles) {
      neon::tile_8xn<12>(neon::consecutive_steps(up, vp, kBlockTiles, in_c), kZero, c, 0, false, 0.0f, 0.0f);
    } else {
      neon::Tile<kBlockChannels, NR> t;
      t.set_bias(kZero);
      for (int ic = 0; ic < in_c; ++ic) t.fma(up + ic * kBlockChannels, vp + ic * kBlockTiles);
      t.store(c, 0);
    }
  }
}

// The 1-D output transform A^T m of winograd::output_transform_1d, the 4 tiles of a vector each a
// lane: m0..m5 in R(0)..R(5), y0..y3 out in R(0), R(1), R(6), R(2); v31 = {2, 4, 8, -}. The
// products by 2, 4 and 8 are exact, so fused or not they round as the template.
#define XFEAT_WO01(R) "fadd " R(6) ", " R(1) ", " R(2) "\n"  /* s12 */
#define XFEAT_WO02(R) "fsub " R(1) ", " R(1) ", " R(2) "\n"  /* d12 */
#define XFEAT_WO03(R) "fadd " R(7) ", " R(3) ", " R(4) "\n"  /* s34 */
#define XFEAT_WO04(R) "fsub " R(3) ", " R(3) ", " R(4) "\n"  /* d34 */
#define XFEAT_WO05(R) "fadd " R(0) ", " R(0) ", " R(6) "\n"  /* m0 + s12 */
#define XFEAT_WO06(R) "fmul " R(2) ", " R(3) ", v31.s[2]\n"  /* 8 d34 */
#define XFEAT_WO07(R) "fadd " R(0) ", " R(0) ", " R(7) "\n"  /* y0 */
#define XFEAT_WO08(R) "fadd " R(2) ", " R(1) ", " R(2) "\n"  /* d12 + 8 d34 */
#define XFEAT_WO09(R) "fmla " R(1) ", " R(3) ", v31.s[0]\n"  /* y1 */
#define XFEAT_WO10(R) "fmla " R(6) ", " R(7) ", v31.s[1]\n"  /* y2 */
#define XFEAT_WO11(R) "fadd " R(2) ", " R(2) ", " R(5) "\n"  /* y3 */
// + bias (v30), clamp to v28..v29.
#define XFEAT_WO12(R) "fadd " R(0) ", " R(0) ", v30.4s\n fadd " R(1) ", " R(1) ", v30.4s\n"
#define XFEAT_WO13(R) "fadd " R(6) ", " R(6) ", v30.4s\n fadd " R(2) ", " R(2) ", v30.4s\n"
#define XFEAT_WO14(R) "fmax " R(0) ", " R(0) ", v28.4s\n fmax " R(1) ", " R(1) ", v28.4s\n"
#define XFEAT_WO15(R) "fmax " R(6) ", " R(6) ", v28.4s\n fmax " R(2) ", " R(2) ", v28.4s\n"
#define XFEAT_WO16(R) "fmin " R(0) ", " R(0) ", v29.4s\n fmin " R(1) ", " R(1) ", v29.4s\n"
#define XFEAT_WO17(R) "fmin " R(6) ", " R(6) ", v29.4s\n fmin " R(2) ", " R(2) ", v29.4s\n"
#define XFEAT_WO_1D(P) \
  P(XFEAT_WO01) P(XFEAT_WO02) P(XFEAT_WO03) P(XFEAT_WO04) P(XFEAT_WO05) P(XFEAT_WO06) P(XFEAT_WO07) P(XFEAT_WO08) \
  P(XFEAT_WO09) P(XFEAT_WO10) P(XFEAT_WO11)
#define XFEAT_WO_CLAMP(P) P(XFEAT_WO12) P(XFEAT_WO13) P(XFEAT_WO14) P(XFEAT_WO15) P(XFEAT_WO16) P(XFEAT_WO17)
// Four register sets: A v0-v7, B v16-v23, C v8-v15, D the ones A and B free (v3 v4 v5 v7 v19 v20
// v21 v23).
#define XFEAT_OA(n) "v" #n ".4s"
#define XFEAT_OB(n) XFEAT_OB_##n
#define XFEAT_OB_0 "v16.4s"
#define XFEAT_OB_1 "v17.4s"
#define XFEAT_OB_2 "v18.4s"
#define XFEAT_OB_3 "v19.4s"
#define XFEAT_OB_4 "v20.4s"
#define XFEAT_OB_5 "v21.4s"
#define XFEAT_OB_6 "v22.4s"
#define XFEAT_OB_7 "v23.4s"
#define XFEAT_OC(n) XFEAT_OC_##n
#define XFEAT_OC_0 "v8.4s"
#define XFEAT_OC_1 "v9.4s"
#define XFEAT_OC_2 "v10.4s"
#define XFEAT_OC_3 "v11.4s"
#define XFEAT_OC_4 "v12.4s"
#define XFEAT_OC_5 "v13.4s"
#define XFEAT_OC_6 "v14.4s"
#define XFEAT_OC_7 "v15.4s"
#define XFEAT_OD(n) XFEAT_OD_##n
#define XFEAT_OD_0 "v3.4s"
#define XFEAT_OD_1 "v4.4s"
#define XFEAT_OD_2 "v5.4s"
#define XFEAT_OD_3 "v7.4s"
#define XFEAT_OD_4 "v19.4s"
#define XFEAT_OD_5 "v20.4s"
#define XFEAT_OD_6 "v21.4s"
#define XFEAT_OD_7 "v23.4s"
#define XFEAT_WO_AB(I) I(XFEAT_OA) I(XFEAT_OB)
#define XFEAT_WO_CD(I) I(XFEAT_OC) I(XFEAT_OD)
// Row r of the result (y[r][0..3]: one vector per tile column, a lane per tile) transposed into the
// 4 tiles' row r and stored at dst (4 contiguous vectors); temporaries T0-T3, results in S0-S3.
#define XFEAT_WO_ROW(Y0, Y1, Y2, Y3, T0, T1, T2, T3, S0, S1, S2, S3)                                \
  "trn1 v" T0 ".4s, v" Y0 ".4s, v" Y1 ".4s\n trn2 v" T1 ".4s, v" Y0 ".4s, v" Y1 ".4s\n"             \
  "trn1 v" T2 ".4s, v" Y2 ".4s, v" Y3 ".4s\n trn2 v" T3 ".4s, v" Y2 ".4s, v" Y3 ".4s\n"             \
  "trn1 v" S0 ".2d, v" T0 ".2d, v" T2 ".2d\n trn1 v" S1 ".2d, v" T1 ".2d, v" T3 ".2d\n"             \
  "trn2 v" S2 ".2d, v" T0 ".2d, v" T2 ".2d\n trn2 v" S3 ".2d, v" T1 ".2d, v" T3 ".2d\n"             \
  "stp q" S0 ", q" S1 ", [%[dst]]\n stp q" S2 ", q" S3 ", [%[dst], #32]\n add %[dst], %[dst], %[ds]\n"

// One output channel of a group of 4 tiles, in assembly (GCC's schedule puts the loads and stores
// behind the arithmetic, where the in-order A53 stalls on them): m at M[0][0][0] of the channel and
// group (M[36][8][12]); k = {2, 4, 8, -, bias, out_min, out_max, -}; the 4 output rows of the 4
// tiles to dst + r * dst_bytes, 4 contiguous vectors each. Row pass (M A, two rows a step, into
// t on the stack), then the column pass of the 4 columns, two at a time, all in registers for the
// transposes.
void transform_output_group(const float* m, const float* k, float* dst, ptrdiff_t dst_bytes) {
  alignas(16) float t[kInputTile * kTile * 4];  // [row][col][4 tiles]
  float* tp = t;
  int n;
  asm volatile(
      "ldp q31, q24, [%[k]]\n mov %w[n], #3\n"
      "dup v30.4s, v24.s[0]\n dup v28.4s, v24.s[1]\n dup v29.4s, v24.s[2]\n"
      "1:\n"
      "ldr q0, [%[m]]\n ldr q1, [%[m], #384]\n ldr q2, [%[m], #768]\n"
      "ldr q3, [%[m], #1152]\n ldr q4, [%[m], #1536]\n ldr q5, [%[m], #1920]\n"
      "ldr q16, [%[m], #2304]\n ldr q17, [%[m], #2688]\n ldr q18, [%[m], #3072]\n"
      "ldr q19, [%[m], #3456]\n ldr q20, [%[m], #3840]\n ldr q21, [%[m], #4224]\n"
      "add %[m], %[m], #2304\n add %[m], %[m], #2304\n subs %w[n], %w[n], #1\n"
      XFEAT_WO_1D(XFEAT_WO_AB)
      "stp q0, q1, [%[t]]\n stp q6, q2, [%[t], #32]\n stp q16, q17, [%[t], #64]\n stp q22, q18, [%[t], #96]\n"
      "add %[t], %[t], #128\n b.ne 1b\n"
      "sub %[t], %[t], #384\n"
      // Columns 0 and 1, then 2 and 3: t[0..5][c].
      "ldr q0, [%[t]]\n ldr q1, [%[t], #64]\n ldr q2, [%[t], #128]\n"
      "ldr q3, [%[t], #192]\n ldr q4, [%[t], #256]\n ldr q5, [%[t], #320]\n"
      "ldr q16, [%[t], #16]\n ldr q17, [%[t], #80]\n ldr q18, [%[t], #144]\n"
      "ldr q19, [%[t], #208]\n ldr q20, [%[t], #272]\n ldr q21, [%[t], #336]\n"
      XFEAT_WO_1D(XFEAT_WO_AB) XFEAT_WO_CLAMP(XFEAT_WO_AB)
      "ldr q8, [%[t], #32]\n ldr q9, [%[t], #96]\n ldr q10, [%[t], #160]\n"
      "ldr q11, [%[t], #224]\n ldr q12, [%[t], #288]\n ldr q13, [%[t], #352]\n"
      "ldr q3, [%[t], #48]\n ldr q4, [%[t], #112]\n ldr q5, [%[t], #176]\n"
      "ldr q7, [%[t], #240]\n ldr q19, [%[t], #304]\n ldr q20, [%[t], #368]\n"
      XFEAT_WO_1D(XFEAT_WO_CD) XFEAT_WO_CLAMP(XFEAT_WO_CD)
      // y[r][c] of columns A, B, C, D: row 0 in v0 v16 v8 v3, 1 in v1 v17 v9 v4, 2 in v6 v22 v14
      // v21, 3 in v2 v18 v10 v5.
      XFEAT_WO_ROW("0", "16", "8", "3", "24", "25", "26", "27", "11", "12", "13", "15")
      XFEAT_WO_ROW("1", "17", "9", "4", "7", "19", "20", "23", "0", "16", "8", "3")
      XFEAT_WO_ROW("6", "22", "14", "21", "24", "25", "26", "27", "11", "12", "13", "15")
      XFEAT_WO_ROW("2", "18", "10", "5", "7", "19", "20", "23", "0", "16", "8", "3")
      : [m] "+r"(m), [t] "+r"(tp), [dst] "+r"(dst), [n] "=&r"(n)
      : [k] "r"(k), [ds] "r"(dst_bytes)
      : "cc", "memory", "v0", "v1", "v2", "v3", "v4", "v5", "v6", "v7", "v8", "v9", "v10", "v11", "v12", "v13",
        "v14", "v15", "v16", "v17", "v18", "v19", "v20", "v21", "v22", "v23", "v24", "v25", "v26", "v27", "v28",
        "v29", "v30", "v31");
}

#undef XFEAT_WO01
#undef XFEAT_WO02
#undef XFEAT_WO03
#undef XFEAT_WO04
#undef XFEAT_WO05
#undef XFEAT_WO06
#undef XFEAT_WO07
#undef XFEAT_WO08
#undef XFEAT_WO09
#undef XFEAT_WO10
#undef XFEAT_WO11
#undef XFEAT_WO12
#undef XFEAT_WO13
#undef XFEAT_WO14
#undef XFEAT_WO15
#undef XFEAT_WO16
#undef XFEAT_WO17
#undef XFEAT_WO_1D
#undef XFEAT_WO_CLAMP
#undef XFEAT_OA
#undef XFEAT_OB
#undef XFEAT_OC
#undef XFEAT_OD
#undef XFEAT_OB_0
#undef XFEAT_OB_1
#undef XFEAT_OB_2
#undef XFEAT_OB_3
#undef XFEAT_OB_4
#undef XFEAT_OB_5
#undef XFEAT_OB_6
#undef XFEAT_OB_7
#undef XFEAT_OC_0
#undef XFEAT_OC_1
#undef XFEAT_OC_2
#undef XFEAT_OC_3
#undef XFEAT_OC_4
#undef XFEAT_OC_5
#undef XFEAT_OC_6
#undef XFEAT_OC_7
#undef XFEAT_OD_0
#undef XFEAT_OD_1
#undef XFEAT_OD_2
#undef XFEAT_OD_3
#undef XFEAT_OD_4
#undef XFEAT_OD_5
#undef XFEAT_OD_6
#undef XFEAT_OD_7
#undef XFEAT_WO_AB
#undef XFEAT_WO_CD
#undef XFEAT_WO_ROW

// Output channel j of the block: Y = A^T (M A) + bias, clamped, into its plane `out`. A group of 4
// consecutive tiles of one tile row, all inside, is stored in place; others through a stack copy,
// only their pixels inside the image.
void transform_output(const float* m, int j, float bias, int h, int w, const TileBlock& b, float* out, float out_min,
                      float out_max) {
  alignas(16) const float k[8] = {2.0f, 4.0f, 8.0f, 0.0f, bias, out_min, out_max, 0.0f};
  for (int i0 = 0; i0 < b.tiles; i0 += 4) {
    const int tiles = std::min(4, b.tiles - i0);
    bool inside = tiles == 4 && b.oy[i0] + kTile <= h && b.ox[i0 + 3] + kTile <= w;
    for (int i = 1; i < 4; ++i) inside = inside && b.oy[i0 + i] == b.oy[i0] && b.ox[i0 + i] == b.ox[i0] + i * kTile;
    const float* mg = m + j * kBlockTiles + i0;
    if (inside) {
      transform_output_group(mg, k, out + static_cast<size_t>(b.oy[i0]) * w + b.ox[i0],
                             static_cast<ptrdiff_t>(w) * sizeof(float));
      continue;
    }
    alignas(16) float rows[kTile][4][kTile];  // [row][tile][col]
    transform_output_group(mg, k, &rows[0][0][0], sizeof(rows[0]));
    for (int r = 0; r < kTile; ++r) {
      for (int i = 0; i < tiles; ++i) {
        const int oy = b.oy[i0 + i] + r, ox = b.ox[i0 + i];
        if (oy >= h) continue;
        float* dst = out + static_cast<size_t>(oy) * w + ox;
        if (ox + kTile <= w) {
          vst1q_f32(dst, vld1q_f32(rows[r][i]));
        } else {
          for (int c = 0; ox + c < w; ++c) dst[c] = rows[r][i][c];
        }
      }
    }
  }
}

}  // namespace

void f32_conv3x3s1p1_wino4x4__neon_8x12(int in_c, int h, int w, const float* in, int out_c, const float* weights,
                                        const float* bias, float* out, float out_min, float out_max, int tile_begin,
                                        int tile_end, float* scratch) {
  assert(in_c > 0 && h > 0 && w > 0 && out_c > 0);
  assert(0 <= tile_begin && tile_begin <= tile_end && tile_end <= winograd::tile_count(h, w));
  assert(in != nullptr && weights != nullptr && bias != nullptr && out != nullptr && scratch != nullptr);
  assert(!(out_min > out_max));
  float* v = scratch;                                                            // V[36][in_c][12]
  float* m = scratch + static_cast<size_t>(kPositions) * in_c * kBlockTiles;  // M[36][8][12]
  const size_t plane = static_cast<size_t>(h) * w;
  const size_t block_weights = static_cast<size_t>(kPositions) * in_c * kBlockChannels;
  const int tiles_x = winograd::tiles_x(w);
  for (int t0 = tile_begin; t0 < tile_end; t0 += kBlockTiles) {
    const TileBlock b = make_block(t0, std::min(kBlockTiles, tile_end - t0), tiles_x);
    transform_input(in_c, h, w, in, b, v);
    for (int oc0 = 0; oc0 < out_c; oc0 += kBlockChannels) {
      const float* u = weights + static_cast<size_t>(oc0 / kBlockChannels) * block_weights;
      if (b.tiles4 == 12) multiply<12>(in_c, u, v, m);
      else if (b.tiles4 == 8) multiply<8>(in_c, u, v, m);
      else multiply<4>(in_c, u, v, m);
      const int channels = std::min(kBlockChannels, out_c - oc0);
      for (int j = 0; j < channels; ++j)
        transform_output(m, j, bias[oc0 + j], h, w, b, out + (oc0 + j) * plane, out_min, out_max);
    }
  }
}

}  // namespace xfeat::kernels
