// Winograd F(4x4, 3x3) (Lavin and Gray 2016; ncnn's conv3x3s1_winograd43): a 3x3 stride-1
// convolution computed per 4x4 output tile from the 6x6 input tile around it, as
//   Y = A^T [ (G g G^T) (.) (B^T d B) ] A        ((.) elementwise over the 36 positions)
// so each output pixel costs 36 / 16 = 2.25 multiply-adds per input channel instead of 9. The
// weight transform U = G g G^T runs once, at codegen (pack_winograd_weights); the kernels
// (runtime/kernels/generic/f32_conv3x3s1p1_wino4x4.cc, the specification, and the NEON one) run the
// input transform V = B^T d B, the 36 channel reductions M = sum_ic U V, and the output transform.
// Host and device code: no intrinsics here.
//
// Error (tests/kernels/winograd_test.cc): the transforms' coefficients (up to 5 in B, 8 in A, 1/24
// in G) amplify rounding, so the result is not within the direct convolution's bound. Against the
// exact convolution the tested bound is
//   |wino - exact| <= kWinogradErrorFactor * FLT_EPSILON * sqrt(K) * (|bias| + sum |w| * max|x|)
// with K = 9 * in_c + 1 and max|x| over the output pixel's 6x6 input tile (the transforms mix the
// whole tile into each pixel).
//
// Weight layout WeightLayout::kWinograd4x4Blocked8 (weight_layout.h): output channels blocked by 8
// as kOutputBlocked8, with the 36 positions outermost inside a block, so a GEMM over input
// channels at one position reads contiguous 8-float columns:
//   packed[((ob * 36 + p) * in_c + ic) * 8 + j] = U[ob * 8 + j][ic][p],  p = 6 * row + col.
#pragma once

#include <cstddef>

namespace xfeat::kernels::winograd {

constexpr int kTile = 4;                        // output pixels per tile side
constexpr int kInputTile = 6;                   // input pixels per tile side: kTile + 3 - 1
constexpr int kPositions = kInputTile * kInputTile;  // 36
constexpr int kBlockTiles = 12;                 // tiles per GEMM block (the 8 x 12 register tile's columns)
constexpr int kBlockChannels = 8;               // output channels per block (kWinograd4x4Blocked8)
constexpr float kWinogradErrorFactor = 8.0f;    // the bound above; 0.3 of it measured (tests/kernels/winograd_test.cc)

// G (6 x 3), in double for the weight transform.
inline constexpr double kG[kInputTile][3] = {
    {1.0 / 4, 0.0, 0.0},
    {-1.0 / 6, -1.0 / 6, -1.0 / 6},
    {-1.0 / 6, 1.0 / 6, -1.0 / 6},
    {1.0 / 24, 1.0 / 12, 1.0 / 6},
    {1.0 / 24, -1.0 / 12, 1.0 / 6},
    {0.0, 0.0, 1.0},
};

// U = G g G^T for one 3x3 kernel g (row-major), in double, rounded once to float.
inline void transform_kernel(const float* g, float* u) {
  double t[kInputTile][3];
  for (int i = 0; i < kInputTile; ++i)
    for (int k = 0; k < 3; ++k) t[i][k] = kG[i][0] * g[0 * 3 + k] + kG[i][1] * g[1 * 3 + k] + kG[i][2] * g[2 * 3 + k];
  for (int i = 0; i < kInputTile; ++i)
    for (int j = 0; j < kInputTile; ++j)
      u[i * kInputTile + j] = static_cast<float>(t[i][0] * kG[j][0] + t[i][1] * kG[j][1] + t[i][2] * kG[j][2]);
}

// Tiles of an h x w output, numbered in row-major order from the top left: the kernels compute a
// range [tile_begin, tile_end) of them (every output channel), so threads can share one call by
// tiles, each transforming only its own tiles' input.
constexpr int tiles_x(int w) { return (w + kTile - 1) / kTile; }
constexpr int tile_count(int h, int w) { return (h + kTile - 1) / kTile * tiles_x(w); }

// Tile ranges of a thread split start at multiples of this: the NEON GEMM is 4, 8 or 12 tiles wide,
// so a range of another size would compute padding columns in its last block.
constexpr int kTileRangeGrain = 4;

// Scratch of one kernel call, in floats: the transformed input of a block of tiles
// (V[36][in_c][12]) and the block's reductions (M[36][8][12]). The caller owns it (the arena).
constexpr size_t scratch_floats(int in_c) {
  return static_cast<size_t>(kPositions) * kBlockTiles * (static_cast<size_t>(in_c) + kBlockChannels);
}

// The 1-D transforms, one 6-vector (or 6 vectors, lane-wise) at a time; T is float or a SIMD
// vector with +, - and * by float. The generic and NEON kernels run exactly these operations.
// B^T d (d0..d5 -> o0..o5).
template <typename T>
inline void input_transform_1d(const T d[6], T o[6]) {
  const T t12a = d[4] - d[2] * 4.0f, t12b = d[3] - d[1] * 4.0f;
  const T t34a = d[4] - d[2], t34b = (d[3] - d[1]) * 2.0f;
  o[0] = d[0] * 4.0f - d[2] * 5.0f + d[4];
  o[1] = t12a + t12b;
  o[2] = t12a - t12b;
  o[3] = t34a + t34b;
  o[4] = t34a - t34b;
  o[5] = d[1] * 4.0f - d[3] * 5.0f + d[5];
}

// A^T m (m0..m5 -> y0..y3).
template <typename T>
inline void output_transform_1d(const T m[6], T y[4]) {
  const T s12 = m[1] + m[2], d12 = m[1] - m[2];
  const T s34 = m[3] + m[4], d34 = m[3] - m[4];
  y[0] = m[0] + s12 + s34;
  y[1] = d12 + d34 * 2.0f;
  y[2] = s12 + s34 * 4.0f;
  y[3] = d12 + d34 * 8.0f + m[5];
}

}  // namespace xfeat::kernels::winograd
