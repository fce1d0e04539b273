// extract() must not touch the heap after construction: this binary replaces the global
// allocation functions (operator new/delete and malloc's family) with counting versions and
// counts over 20 frames. Expected: 0.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "runtime/extractor.h"
#include "xfeat_model.h"

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* __libc_memalign(size_t, size_t);
extern "C" void __libc_free(void*);

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" void* malloc(size_t n) {
  count();
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t m) {
  count();
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, size_t n) {
  count();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }

void* operator new(size_t n) {
  count();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n) { return operator new(n); }
void* operator new(size_t n, std::align_val_t a) {
  count();
  if (void* p = __libc_memalign(static_cast<size_t>(a), n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace xfeat {
namespace {

TEST(Extractor, NoHeapAllocationPerFrame) {
  Extractor extractor(model::default_graph());
  Features features;
  std::vector<uint8_t> frame(static_cast<size_t>(extractor.frame_width()) * extractor.frame_height());
  for (size_t i = 0; i < frame.size(); ++i) frame[i] = static_cast<uint8_t>((i * 2654435761u) >> 24);

  // The counter itself is checked first, so a silent interposition failure cannot pass.
  g_counting = true;
  void* probe = std::malloc(16);
  delete new int(1);
  g_counting = false;
  std::free(probe);
  ASSERT_EQ(g_allocations.load(), 2) << "allocation counting does not work in this binary";

  g_allocations = 0;
  g_counting = true;
  int keypoints = 0;
  for (int i = 0; i < 20; ++i) {
    frame[i] ^= 0xff;  // frames differ, as from a camera
    Status s = extractor.extract(frame.data(), extractor.frame_width(), features);
    if (!s) break;
    keypoints += features.count;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations during 20 extract() calls";
  EXPECT_GT(keypoints, 0);
}

}  // namespace
}  // namespace xfeat
