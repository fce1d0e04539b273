// Space-to-depth by 8x8 cells (see f32_space_to_depth8__generic, the specification): AVX-512F,
// 16 cells per iteration. A copy, so bit-exact.
//
// Layout: in is h x w, out is 64 x (h/8) x (w/8): out[ky*8+kx][y][x] = in[y*8+ky][x*8+kx].
// Per input row (one ky of a cell row) and 16 cells: 8 loads of the 128 floats (float 8c + kx of
// cell c), three rounds of unzips (even/odd lanes of vector pairs, one bit of kx a round) give
// each kx's 16 cells in one vector, stored to its output plane. Tails: the last 1-15 cells of a
// row with masked loads and stores.
#include <immintrin.h>

#include <algorithm>
#include <cassert>
#include <cstddef>

#include "runtime/kernels/x86/kernels_avx512.h"

namespace xfeat::kernels {
namespace {

constexpr int kCell = 8;
constexpr int kLanes = 16;

inline __mmask16 first_lanes(int n) {
  return static_cast<__mmask16>(n >= kLanes ? 0xffff : n <= 0 ? 0 : (1u << n) - 1);
}

// in: the 8 vectors of 16 cells' floats (float 8c + kx); out[kx]: kx of the 16 cells.
void unzip_cells(const __m512 (&in)[kCell], __m512 (&out)[kCell]) {
  // Function-local index constants: a -mavx512f TU may run none at static initialisation.
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
  // Round r splits each run of 8 >> r vectors into its even and odd floats: kx bit r.
  __m512 a[kCell], b[kCell];
  for (int q = 0; q < 4; ++q) {  // bit 0: a[0..3] even kx, a[4..7] odd
    a[q] = _mm512_permutex2var_ps(in[2 * q], even, in[2 * q + 1]);
    a[q + 4] = _mm512_permutex2var_ps(in[2 * q], odd, in[2 * q + 1]);
  }
  for (int half = 0; half < 2; ++half)  // bit 1
    for (int q = 0; q < 2; ++q) {
      const __m512* s = a + 4 * half;
      b[4 * half + q] = _mm512_permutex2var_ps(s[2 * q], even, s[2 * q + 1]);
      b[4 * half + q + 2] = _mm512_permutex2var_ps(s[2 * q], odd, s[2 * q + 1]);
    }
  for (int k = 0; k < 4; ++k) {  // bit 2 of the run b[4 * bit0 + 2 * bit1 + (0, 1)]
    const int bit0 = k >> 1, bit1 = k & 1;
    const __m512 lo = b[4 * bit0 + 2 * bit1], hi = b[4 * bit0 + 2 * bit1 + 1];
    out[bit0 + 2 * bit1] = _mm512_permutex2var_ps(lo, even, hi);
    out[bit0 + 2 * bit1 + 4] = _mm512_permutex2var_ps(lo, odd, hi);
  }
}

}  // namespace

void f32_space_to_depth8__avx512f_x16(int h, int w, const float* in, float* out, int row_begin, int row_end) {
  assert(h > 0 && w > 0 && h % kCell == 0 && w % kCell == 0);
  assert(in != nullptr && out != nullptr);
  const int cells_h = h / kCell;
  const int cells_w = w / kCell;
  assert(0 <= row_begin && row_begin <= row_end && row_end <= cells_h);
  const size_t out_plane = static_cast<size_t>(cells_h) * cells_w;
  for (int y = row_begin; y < row_end; ++y) {
    for (int ky = 0; ky < kCell; ++ky) {
      const float* src = in + static_cast<size_t>(y * kCell + ky) * w;
      float* dst = out + ky * kCell * out_plane + static_cast<size_t>(y) * cells_w;
      for (int x = 0; x < cells_w; x += kLanes) {
        const int n = std::min(kLanes, cells_w - x);
        __m512 v[kCell], k[kCell];
        for (int q = 0; q < kCell; ++q)
          v[q] = _mm512_maskz_loadu_ps(first_lanes(kCell * n - kLanes * q), src + kCell * x + kLanes * q);
        unzip_cells(v, k);
        for (int kx = 0; kx < kCell; ++kx) _mm512_mask_storeu_ps(dst + kx * out_plane + x, first_lanes(n), k[kx]);
      }
    }
  }
}

}  // namespace xfeat::kernels
