// Generic similarity tile (see f32_similarity_tile.h).
//
// Register blocking: a block of kRowBlock rows x kColBlock columns accumulates in a local array
// over the 64 descriptor dimensions, so each b_t row segment loaded serves kRowBlock rows and the
// accumulators stay in registers (16 vectors of 4 floats: all of SSE's, half of NEON's). The
// innermost loop runs over contiguous columns and GCC -O3 vectorises it. Tails: columns past the
// last full block run with a run-time width, rows past the last full block one at a time.
#include "runtime/match/f32_similarity_tile.h"

#include <cassert>
#include <cstddef>

#include "xfeat/features.h"

namespace xfeat {
namespace {

constexpr int kRowBlock = 4;
constexpr int kColBlock = 16;

// `full`: cols == kColBlock, known at compile time so the accumulators fit in registers.
template <int rows, bool full>
void similarity_block(const float* __restrict a, const float* __restrict b_t, int b_t_stride, int cols,
                      float* __restrict sim, int sim_stride) {
  const int n = full ? kColBlock : cols;
  float acc[rows][kColBlock] = {};
  for (int k = 0; k < kDescriptorDim; ++k) {
    const float* __restrict b = b_t + static_cast<size_t>(k) * b_t_stride;
    for (int j = 0; j < rows; ++j) {
      const float ak = a[j * kDescriptorDim + k];
      for (int c = 0; c < n; ++c) acc[j][c] += ak * b[c];
    }
  }
  for (int j = 0; j < rows; ++j) {
    for (int c = 0; c < n; ++c) sim[static_cast<size_t>(j) * sim_stride + c] = acc[j][c];
  }
}

template <int rows>
void similarity_rows(const float* a, const float* b_t, int b_t_stride, int cols, float* sim, int sim_stride) {
  int c = 0;
  for (; c + kColBlock <= cols; c += kColBlock) {
    similarity_block<rows, true>(a, b_t + c, b_t_stride, kColBlock, sim + c, sim_stride);
  }
  if (c < cols) similarity_block<rows, false>(a, b_t + c, b_t_stride, cols - c, sim + c, sim_stride);
}

}  // namespace

void f32_similarity_tile__generic(const float* a, int rows, const float* b_t, int b_t_stride, int cols,
                                  float* sim, int sim_stride) {
  assert(rows > 0 && cols > 0);
  assert(cols <= b_t_stride && cols <= sim_stride);
  assert(a != nullptr && b_t != nullptr && sim != nullptr);

  int r = 0;
  for (; r + kRowBlock <= rows; r += kRowBlock) {
    similarity_rows<kRowBlock>(a + static_cast<size_t>(r) * kDescriptorDim, b_t, b_t_stride, cols,
                               sim + static_cast<size_t>(r) * sim_stride, sim_stride);
  }
  for (; r < rows; ++r) {
    similarity_rows<1>(a + static_cast<size_t>(r) * kDescriptorDim, b_t, b_t_stride, cols,
                       sim + static_cast<size_t>(r) * sim_stride, sim_stride);
  }
}

}  // namespace xfeat
