// match() must not touch the heap: the runtime allocates only at construction. The global
// allocation functions of this test binary are replaced by counting ones.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "runtime/match/mnn_matcher.h"
#include "tests/match/random_descriptors.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
// The array and nothrow forms forward to these two by default; deletes only free.
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace xfeat {
namespace {

TEST(MnnMatcher, MatchDoesNotAllocate) {
  constexpr int kCapacity = 2048;
  const std::vector<float> d0 = testing::random_unit_descriptors(1500, 1);
  const std::vector<float> d1 = testing::random_unit_descriptors(1700, 2);

  const long before_construction = g_allocations.load();
  MnnMatcher matcher(kCapacity);
  Matches out(kCapacity);
  EXPECT_GT(g_allocations.load(), before_construction);  // the counter works

  const long before = g_allocations.load();
  for (float min_cossim : {MnnMatcher::kNoMinCossim, 0.1f}) {
    ASSERT_TRUE(matcher.match(d0.data(), 1500, d1.data(), 1700, &out, min_cossim).is_ok());
    ASSERT_TRUE(matcher.match(d1.data(), 1700, d0.data(), 1500, &out, min_cossim).is_ok());
  }
  const bool rejected = !matcher.match(d0.data(), kCapacity + 1, d1.data(), 10, &out).is_ok();  // errors too
  const long during = g_allocations.load() - before;
  EXPECT_TRUE(rejected);
  EXPECT_EQ(during, 0) << "match() allocated " << during << " times";
}

}  // namespace
}  // namespace xfeat
