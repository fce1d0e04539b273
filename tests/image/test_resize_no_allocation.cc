// AreaResizer::resize() must not touch the heap: the tables are built by the constructor. This
// file replaces malloc's family (for this test binary only; operator new ends in malloc) with
// counting versions, as tests/runtime/test_no_allocation.cc does.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <vector>

#include "runtime/image/resize_area.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);

namespace {
void count() {
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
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

namespace xfeat::image {
namespace {

TEST(ResizeAreaNoAllocation, CounterSeesTheConstructorsTables) {
  // Guards the test below: if the counting malloc were not in effect, zero would prove nothing.
  g_allocations = 0;
  g_counting = true;
  AreaResizer resizer(640, 480, 480, 360);
  g_counting = false;
  EXPECT_GT(g_allocations.load(), 0);
}

TEST(ResizeAreaNoAllocation, ResizeDoesNotAllocate) {
  // One size pair per method: copy, integer box, fractional box, enlarging.
  const int sizes[][4] = {
      {64, 48, 64, 48}, {64, 48, 32, 24}, {640, 480, 480, 360}, {48, 36, 64, 48}};
  for (const auto& s : sizes) {
    std::vector<uint8_t> src(static_cast<size_t>(s[0]) * s[1], 77),
        dst(static_cast<size_t>(s[2]) * s[3]);
    AreaResizer resizer(s[0], s[1], s[2], s[3]);
    g_allocations = 0;
    g_counting = true;
    const Status st = resizer.resize(GrayView{src.data(), s[0], s[1], s[0]}, dst.data(), s[2]);
    g_counting = false;
    ASSERT_TRUE(st.is_ok()) << st.message();
    EXPECT_EQ(g_allocations.load(), 0) << s[0] << "x" << s[1] << " -> " << s[2] << "x" << s[3];
  }
}

}  // namespace
}  // namespace xfeat::image
