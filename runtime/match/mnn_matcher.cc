#include "xfeat/mnn_matcher.h"

#include <algorithm>
#include <cstddef>
#include <limits>

#include "runtime/match/f32_similarity_tile.h"
#if XFEAT_MATCH_NEON
#include "runtime/match/arm/f32_similarity_tile_neon.h"
#elif XFEAT_MATCH_AVX512
#include "runtime/match/x86/f32_similarity_tile_avx512.h"
#endif

namespace xfeat {
namespace {

// 64 x 64 tiles: one tile of d0 rows, one of transposed d1 and the similarities are 16 KiB each,
// so a tile's working set stays in a Cortex-A53/A7 L1/L2.
constexpr int kRowTile = 64;
constexpr int kColTile = 64;

// The tile kernel, fixed at compile time: NEON in aarch64 builds, AVX-512 in x86-64 builds with
// XFEAT_ISA=avx512 (runtime/match/CMakeLists.txt), the generic specification elsewhere.
#if XFEAT_MATCH_NEON
constexpr auto kSimilarityTile = f32_similarity_tile__neon_4x16;
#elif XFEAT_MATCH_AVX512
constexpr auto kSimilarityTile = f32_similarity_tile__avx512f_8x32;
#else
constexpr auto kSimilarityTile = f32_similarity_tile__generic;
#endif

}  // namespace

MnnMatcher::MnnMatcher(int capacity)
    : capacity_(std::max(capacity, 0)),
      d1_t_(static_cast<size_t>(kDescriptorDim) * capacity_),
      tile_(static_cast<size_t>(kRowTile) * kColTile),
      row_best_(capacity_),
      row_arg_(capacity_),
      col_best_(capacity_),
      col_arg_(capacity_) {}

// Rows and columns are both visited in ascending index (row tiles outer, column tiles inner,
// each tile in order), so a strict `>` keeps the first maximum, as torch.argmax does.
void MnnMatcher::reduce_tile(int row0, int rows, int col0, int cols) {
  float* __restrict col_best = col_best_.data() + col0;
  int32_t* __restrict col_arg = col_arg_.data() + col0;
  for (int r = 0; r < rows; ++r) {
    const float* __restrict sim = tile_.data() + static_cast<size_t>(r) * kColTile;
    float best = row_best_[row0 + r];
    int32_t arg = row_arg_[row0 + r];
    for (int c = 0; c < cols; ++c) {
      if (sim[c] > best) {
        best = sim[c];
        arg = col0 + c;
      }
    }
    row_best_[row0 + r] = best;
    row_arg_[row0 + r] = arg;
    const int32_t i = row0 + r;
    for (int c = 0; c < cols; ++c) {  // branch-free select: vectorises
      const bool greater = sim[c] > col_best[c];
      col_best[c] = greater ? sim[c] : col_best[c];
      col_arg[c] = greater ? i : col_arg[c];
    }
  }
}

Status MnnMatcher::match(const float* d0, int n0, const float* d1, int n1, Matches* out,
                         float min_cossim) {
  if (out == nullptr) return Status::error("MnnMatcher::match: no output");
  out->count = 0;
  if (n0 < 0 || n1 < 0 || n0 > capacity_ || n1 > capacity_) {
    return Status::error("MnnMatcher::match: %d x %d descriptors, capacity %d", n0, n1, capacity_);
  }
  if (out->capacity() < std::min(n0, n1)) {
    return Status::error("MnnMatcher::match: output holds %d matches, up to %d possible", out->capacity(),
                         std::min(n0, n1));
  }
  if (n0 == 0 || n1 == 0) return Status::ok();
  if (d0 == nullptr || d1 == nullptr) return Status::error("MnnMatcher::match: null descriptors");

  for (int j = 0; j < n1; ++j) {
    const float* src = d1 + static_cast<size_t>(j) * kDescriptorDim;
    for (int k = 0; k < kDescriptorDim; ++k) d1_t_[static_cast<size_t>(k) * capacity_ + j] = src[k];
  }
  constexpr float kLowest = -std::numeric_limits<float>::infinity();
  std::fill_n(row_best_.begin(), n0, kLowest);
  std::fill_n(row_arg_.begin(), n0, 0);
  std::fill_n(col_best_.begin(), n1, kLowest);
  std::fill_n(col_arg_.begin(), n1, 0);

  for (int row0 = 0; row0 < n0; row0 += kRowTile) {
    const int rows = std::min(kRowTile, n0 - row0);
    for (int col0 = 0; col0 < n1; col0 += kColTile) {
      const int cols = std::min(kColTile, n1 - col0);
      kSimilarityTile(d0 + static_cast<size_t>(row0) * kDescriptorDim, rows, d1_t_.data() + col0, capacity_, cols,
                      tile_.data(), kColTile);
      reduce_tile(row0, rows, col0, cols);
    }
  }

  const bool thresholded = min_cossim > 0.0f;  // the reference ignores min_cossim <= 0
  int count = 0;
  for (int i = 0; i < n0; ++i) {
    const int32_t j = row_arg_[i];
    if (col_arg_[j] != i) continue;
    if (thresholded && !(row_best_[i] > min_cossim)) continue;
    out->pairs[count++] = Match{i, j, row_best_[i]};
  }
  out->count = count;
  return Status::ok();
}

Status MnnMatcher::match(const Features& f0, const Features& f1, Matches* out, float min_cossim) {
  if (f0.count > f0.capacity() || f1.count > f1.capacity()) {
    return Status::error("MnnMatcher::match: feature count exceeds its storage");
  }
  return match(f0.descriptors.data(), f0.count, f1.descriptors.data(), f1.count, out, min_cossim);
}

}  // namespace xfeat
