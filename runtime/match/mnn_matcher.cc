#include "xfeat/mnn_matcher.h"

#include <algorithm>
#include <cstddef>
#include <limits>

#include "runtime/match/f32_similarity_argmax_tile.h"
#include "runtime/threads/thread_pool.h"
#if XFEAT_MATCH_NEON
#include "runtime/match/arm/f32_similarity_tile_neon.h"
#elif XFEAT_MATCH_AVX512
#include "runtime/match/x86/f32_similarity_tile_avx512.h"
#endif

namespace xfeat {
namespace {

// Each part's rows meet d1 one band of kColTile columns at a time: a band of transposed d1 is
// 32 KiB, so it stays in a Cortex-A53/A7 L1/L2 while the part's rows stream past it.
constexpr int kColTile = 128;
// Row ranges are multiples of the kernels' register rows; columns are padded to their width.
constexpr int kRowGrain = 8;
constexpr int kColumnPadding = 8;
constexpr float kLowest = -std::numeric_limits<float>::infinity();

// The tile kernel, fixed at compile time: NEON in aarch64 builds, AVX-512 in x86-64 builds with
// XFEAT_ISA=avx512 (runtime/match/CMakeLists.txt), the generic specification elsewhere.
#if XFEAT_MATCH_NEON
constexpr auto kArgmaxTile = f32_similarity_argmax_tile__neon_8x8;
#elif XFEAT_MATCH_AVX512
constexpr auto kArgmaxTile = f32_similarity_argmax_tile__avx512f_8x32;
#else
constexpr auto kArgmaxTile = f32_similarity_argmax_tile__generic;
#endif

int round_up(int n, int m) { return (n + m - 1) / m * m; }

}  // namespace

MnnMatcher::MnnMatcher(int capacity, ThreadPool* pool)
    : capacity_(std::max(capacity, 0)),
      stride_(round_up(capacity_, kColumnPadding)),
      pool_(pool),
      parts_(pool ? pool->threads() : 1),
      d1_t_(static_cast<size_t>(kDescriptorDim) * stride_),
      row_best_(capacity_),
      row_arg_(capacity_),
      col_best_(static_cast<size_t>(parts_) * stride_),
      col_arg_(static_cast<size_t>(parts_) * stride_) {}

// Rows and columns are both visited in ascending index within a part (bands in order, the
// kernel's own order inside a band), so a strict `>` keeps the first maximum, as torch.argmax does.
void MnnMatcher::match_rows(int part, int begin, int end) {
  float* col_best = col_best_.data() + static_cast<size_t>(part) * stride_;
  int32_t* col_arg = col_arg_.data() + static_cast<size_t>(part) * stride_;
  std::fill_n(col_best, round_up(n1_, kColumnPadding), kLowest);
  std::fill_n(col_arg, round_up(n1_, kColumnPadding), 0);
  if (begin >= end) return;
  std::fill(row_best_.begin() + begin, row_best_.begin() + end, kLowest);
  std::fill(row_arg_.begin() + begin, row_arg_.begin() + end, 0);
  for (int col0 = 0; col0 < n1_; col0 += kColTile) {
    const SimilarityMaxima m{row_best_.data() + begin, row_arg_.data() + begin, col_best + col0, col_arg + col0};
    kArgmaxTile(d0_ + static_cast<size_t>(begin) * kDescriptorDim, end - begin, begin, d1_t_.data() + col0, stride_,
                std::min(kColTile, n1_ - col0), col0, m);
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
    for (int k = 0; k < kDescriptorDim; ++k) d1_t_[static_cast<size_t>(k) * stride_ + j] = src[k];
  }
  d0_ = d0;
  n1_ = n1;
  const auto part_rows = [&](int first, int last) {
    for (int p = first; p < last; ++p) {
      int begin = 0, end = 0;
      ThreadPool::chunk(n0, kRowGrain, parts_, p, &begin, &end);
      match_rows(p, begin, end);
    }
  };
  parallel_for_or_inline(pool_, parts_, 1, part_rows);

  // Part 0 takes each column's best from the later parts (higher rows) only when strictly greater.
  float* col_best = col_best_.data();
  int32_t* col_arg = col_arg_.data();
  for (int p = 1; p < parts_; ++p) {
    const float* best = col_best_.data() + static_cast<size_t>(p) * stride_;
    const int32_t* arg = col_arg_.data() + static_cast<size_t>(p) * stride_;
    for (int j = 0; j < n1; ++j) {
      const bool greater = best[j] > col_best[j];
      col_best[j] = greater ? best[j] : col_best[j];
      col_arg[j] = greater ? arg[j] : col_arg[j];
    }
  }

  const bool thresholded = min_cossim > 0.0f;  // the reference ignores min_cossim <= 0
  int count = 0;
  for (int i = 0; i < n0; ++i) {
    const int32_t j = row_arg_[i];
    if (col_arg[j] != i) continue;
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
