// Counting heap allocations, for the tests that prove a code path never touches the heap.
//
// Including this header REPLACES the global allocation functions of the whole binary: every form
// of operator new/delete and malloc, calloc, realloc and free (through glibc's __libc_*). Include
// it in exactly one translation unit of a test binary (a second one would define them twice).
// Sanitizer runtimes provide their own array and nothrow forms of operator new, so all forms are
// replaced here: none can bypass the counter.
//
//   AllocationCounter::start();   // count from zero, on every thread
//   matcher.match(...);
//   AllocationCounter::stop();
//   EXPECT_EQ(AllocationCounter::count(), 0);
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* __libc_memalign(size_t, size_t);
extern "C" void __libc_free(void*);

namespace xfeat::testing {

class AllocationCounter {
 public:
  // Resets the count to 0 and counts every allocation, on any thread, until stop().
  static void start() {
    allocations_.store(0, std::memory_order_relaxed);
    largest_.store(0, std::memory_order_relaxed);
    counting_.store(true, std::memory_order_relaxed);
  }
  static void stop() { counting_.store(false, std::memory_order_relaxed); }
  // Allocations between the last start() and stop() (or now, while counting).
  static long count() { return allocations_.load(std::memory_order_relaxed); }
  // The largest of them, in bytes (malloc and operator new; 0 for calloc and realloc).
  static size_t largest() { return largest_.load(std::memory_order_relaxed); }

  // Counts one malloc and one operator new: 2 when the replacement is in effect in this binary,
  // so a silent interposition failure cannot pass a test for 0.
  static long probe() {
    start();
    void* p = std::malloc(16);
    delete new int(1);
    stop();
    std::free(p);
    return count();
  }

  // For the replacement functions below.
  static void note(size_t bytes = 0) {
    if (!counting_.load(std::memory_order_relaxed)) return;
    allocations_.fetch_add(1, std::memory_order_relaxed);
    size_t seen = largest_.load(std::memory_order_relaxed);
    while (bytes > seen && !largest_.compare_exchange_weak(seen, bytes, std::memory_order_relaxed)) {
    }
  }

 private:
  static inline std::atomic<bool> counting_{false};
  static inline std::atomic<long> allocations_{0};
  static inline std::atomic<size_t> largest_{0};
};

}  // namespace xfeat::testing

namespace xfeat::testing::allocation_counter_detail {

inline void* allocate(size_t n, size_t align = alignof(std::max_align_t)) noexcept {
  AllocationCounter::note(n);
  if (n == 0) n = 1;
  return align <= alignof(std::max_align_t) ? __libc_malloc(n) : __libc_memalign(align, n);
}
inline void* allocate_or_throw(size_t n, size_t align = alignof(std::max_align_t)) {
  if (void* p = allocate(n, align)) return p;
  throw std::bad_alloc();
}
inline size_t to_size(std::align_val_t a) { return static_cast<size_t>(a); }

}  // namespace xfeat::testing::allocation_counter_detail

namespace xfeat_counted_heap = xfeat::testing::allocation_counter_detail;

extern "C" void* malloc(size_t n) {
  xfeat::testing::AllocationCounter::note(n);
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t m) {
  xfeat::testing::AllocationCounter::note();
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, size_t n) {
  xfeat::testing::AllocationCounter::note();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }

void* operator new(size_t n) { return xfeat_counted_heap::allocate_or_throw(n); }
void* operator new[](size_t n) { return xfeat_counted_heap::allocate_or_throw(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { return xfeat_counted_heap::allocate(n); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return xfeat_counted_heap::allocate(n); }
void* operator new(size_t n, std::align_val_t a) {
  return xfeat_counted_heap::allocate_or_throw(n, xfeat_counted_heap::to_size(a));
}
void* operator new[](size_t n, std::align_val_t a) {
  return xfeat_counted_heap::allocate_or_throw(n, xfeat_counted_heap::to_size(a));
}
void* operator new(size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return xfeat_counted_heap::allocate(n, xfeat_counted_heap::to_size(a));
}
void* operator new[](size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return xfeat_counted_heap::allocate(n, xfeat_counted_heap::to_size(a));
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t) noexcept { __libc_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
