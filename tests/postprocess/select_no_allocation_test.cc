// select() must not touch the heap: the runtime allocates only at construction. The global
// allocation functions of this test binary are replaced by counting ones.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#include "runtime/postprocess/sparse_keypoints.h"

namespace {

std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t size, std::size_t align) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  if (align <= alignof(std::max_align_t)) return std::malloc(size);
  return std::aligned_alloc(align, (size + align - 1) / align * align);
}

void* counted_alloc_or_throw(std::size_t size, std::size_t align) {
  if (void* p = counted_alloc(size, align)) return p;
  throw std::bad_alloc();
}

constexpr std::size_t kDefaultAlign = alignof(std::max_align_t);

}  // namespace

// Every form is replaced: sanitizer runtimes provide their own array and nothrow forms, which
// would otherwise bypass the counter.
void* operator new(std::size_t n) { return counted_alloc_or_throw(n, kDefaultAlign); }
void* operator new[](std::size_t n) { return counted_alloc_or_throw(n, kDefaultAlign); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n, kDefaultAlign); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n, kDefaultAlign); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_alloc_or_throw(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_alloc_or_throw(n, static_cast<std::size_t>(a)); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_alloc(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_alloc(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace xfeat {
namespace {

TEST(SparseKeypointSelector, SelectDoesNotAllocate) {
  constexpr int kW = 480, kH = 352, kCapacity = 4096;
  const int cells = (kW / kCellSize) * (kH / kCellSize);
  // A dense, textured heatmap: many candidates, so NMS, scoring, sort and sampling all run.
  std::vector<float> heat(kW * kH), reliability(cells, 0.8f), descriptors(kDescriptorDim * cells, 0.125f);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) heat[y * kW + x] = 0.06f + 0.001f * ((x * 7 + y * 13) % 29);
  std::vector<float> xy(2 * kCapacity), scores(kCapacity), out(kDescriptorDim * kCapacity);

  const long before_construction = g_allocations.load();
  SparseKeypointSelector selector(kW, kH, kCapacity);
  EXPECT_GT(g_allocations.load(), before_construction);  // the counter works

  const SparseMaps maps{heat.data(), reliability.data(), descriptors.data(), kW, kH};
  const long before = g_allocations.load();
  const int n = selector.select(maps, 0.05f, kCapacity, 1.0f, 1.0f, xy.data(), scores.data(), out.data());
  const long during = g_allocations.load() - before;
  EXPECT_GT(n, 1000);
  EXPECT_EQ(during, 0) << "select() allocated " << during << " times";
}

}  // namespace
}  // namespace xfeat
