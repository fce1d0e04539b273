// The register tile of the matcher's AVX-512 kernels (f32_similarity_tile__avx512f_8x32 and
// f32_similarity_argmax_tile__avx512f_8x32: 8 rows x two vectors of 16 floats) and the lane mask of
// a column tail. Only for files built with AVX-512F.
#pragma once

#include <immintrin.h>

namespace xfeat::avx512_tile {

constexpr int kRows = 8;
constexpr int kVectorFloats = 16;
constexpr int kCols = 2 * kVectorFloats;

// The first n lanes of a vector (none for n <= 0, all for n >= 16).
inline __mmask16 lanes(int n) {
  return static_cast<__mmask16>(n >= kVectorFloats ? 0xffff : n <= 0 ? 0 : (1u << n) - 1);
}

}  // namespace xfeat::avx512_tile
