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
//  3. output transform Y = A^T (M A) per output channel (two at a time), 4 tiles per vector, +
//     bias, clamp; a 4x4 transpose turns it into each tile's 4 columns, stored where the image
//     has them.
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
// Not inlined: the asm tile clobbers every vector register, and inlined beside the transforms it
// changes their register allocation (transform_output's loop: 26 instructions instead of 23).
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

// Output channels j .. j + NC - 1 of the block: Y = A^T (M A) + bias, clamped, into their planes
// out + k * plane. NC = 2 interleaves two channels' independent arithmetic.
template <int NC>
void transform_output(const float* m, int j, const float* bias, int h, int w, const TileBlock& b, float* out,
                      size_t plane, float out_min, float out_max) {
  const int nt = b.tiles;
  const float32x4_t vmin = vdupq_n_f32(out_min), vmax = vdupq_n_f32(out_max);
  for (int i0 = 0; i0 < nt; i0 += 4) {
    float32x4_t t[NC][kInputTile][kTile];  // M A, row by row
#pragma GCC unroll 2  // two independent rows per step: 1% of the kernel (3 or 6: none)
    for (int r = 0; r < kInputTile; ++r) {
      for (int k = 0; k < NC; ++k) {
        float32x4_t row[kInputTile];
        for (int c = 0; c < kInputTile; ++c)
          row[c] = vld1q_f32(m + ((r * kInputTile + c) * kBlockChannels + j + k) * kBlockTiles + i0);
        winograd::output_transform_1d(row, t[k][r]);
      }
    }
    float32x4_t y[NC][kTile][kTile];  // y[channel][row][col], lane = tile
    for (int c = 0; c < kTile; ++c) {
      for (int k = 0; k < NC; ++k) {
        const float32x4_t col[kInputTile] = {t[k][0][c], t[k][1][c], t[k][2][c], t[k][3][c], t[k][4][c], t[k][5][c]};
        float32x4_t o[kTile];
        winograd::output_transform_1d(col, o);
        const float32x4_t vbias = vdupq_n_f32(bias[k]);
        for (int r = 0; r < kTile; ++r) y[k][r][c] = neon::clamp_f32x4(vaddq_f32(o[r], vbias), vmin, vmax);
      }
    }
    const int tiles = std::min(4, nt - i0);
    // 4 consecutive tiles of one tile row, all inside: each output row is 4 contiguous vectors.
    bool inside = tiles == 4 && b.oy[i0] + kTile <= h && b.ox[i0 + 3] + kTile <= w;
    for (int i = 1; i < 4; ++i) inside = inside && b.oy[i0 + i] == b.oy[i0] && b.ox[i0 + i] == b.ox[i0] + i * kTile;
    for (int k = 0; k < NC; ++k) {
      for (int r = 0; r < kTile; ++r) {
        // Transpose: lane i of y[r][c] is tile i's column c.
        const float32x4_t a01 = vtrn1q_f32(y[k][r][0], y[k][r][1]), b01 = vtrn2q_f32(y[k][r][0], y[k][r][1]);
        const float32x4_t a23 = vtrn1q_f32(y[k][r][2], y[k][r][3]), b23 = vtrn2q_f32(y[k][r][2], y[k][r][3]);
        const float32x4_t tile_cols[4] = {
            vreinterpretq_f32_f64(vtrn1q_f64(vreinterpretq_f64_f32(a01), vreinterpretq_f64_f32(a23))),
            vreinterpretq_f32_f64(vtrn1q_f64(vreinterpretq_f64_f32(b01), vreinterpretq_f64_f32(b23))),
            vreinterpretq_f32_f64(vtrn2q_f64(vreinterpretq_f64_f32(a01), vreinterpretq_f64_f32(a23))),
            vreinterpretq_f32_f64(vtrn2q_f64(vreinterpretq_f64_f32(b01), vreinterpretq_f64_f32(b23)))};
        if (inside) {
          float* dst = out + k * plane + static_cast<size_t>(b.oy[i0] + r) * w + b.ox[i0];
          for (int i = 0; i < 4; ++i) vst1q_f32(dst + kTile * i, tile_cols[i]);
          continue;
        }
        for (int i = 0; i < tiles; ++i) {
          const int oy = b.oy[i0 + i] + r, ox = b.ox[i0 + i];
          if (oy >= h) continue;
          float* dst = out + k * plane + static_cast<size_t>(oy) * w;
          if (ox + kTile <= w) {
            vst1q_f32(dst + ox, tile_cols[i]);
          } else {
            float lanes[4];
            vst1q_f32(lanes, tile_cols[i]);
            for (int c = 0; ox + c < w; ++c) dst[ox + c] = lanes[c];
          }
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
      int j = 0;
      for (; j + 2 <= channels; j += 2)
        transform_output<2>(m, j, bias + oc0 + j, h, w, b, out + (oc0 + j) * plane, plane, out_min, out_max);
      if (j < channels) transform_output<1>(m, j, bias + oc0 + j, h, w, b, out + (oc0 + j) * plane, plane, out_min, out_max);
    }
  }
}

}  // namespace xfeat::kernels
