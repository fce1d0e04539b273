#include "runtime/threads/thread_pool.h"

#include <algorithm>
#include <cassert>

namespace xfeat {
namespace {

// Waits first spin this many times on the atomic before sleeping on the condition variable:
// ops of the graph follow each other within microseconds, and a futex wake-up costs tens of
// microseconds on a Cortex-A53, per op. A bounded spin (a few microseconds on an A53, whose
// `yield` is about a cycle; up to ~40 us with x86's `pause`), then sleep, so idle pool threads
// (between frames, or when the machine is oversubscribed) do not burn a core.
constexpr int kSpinIterations = 2000;

inline void cpu_relax() {
#if defined(__aarch64__)
  asm volatile("yield" ::: "memory");
#elif defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

int ThreadPool::hardware_threads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

ThreadPool::ThreadPool(int threads) : threads_(std::max(1, threads)) {
  workers_.reserve(static_cast<size_t>(threads_ - 1));
  for (int i = 1; i < threads_; ++i) workers_.emplace_back([this, i] { worker_main(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
  }
  start_cv_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::chunk(int n, int grain, int chunks, int index, int* begin, int* end) {
  assert(grain >= 1 && chunks >= 1 && index >= 0 && index < chunks);
  const long long units = (static_cast<long long>(n) + grain - 1) / grain;
  const long long first = units * index / chunks, last = units * (index + 1) / chunks;
  *begin = static_cast<int>(std::min<long long>(n, first * grain));
  *end = static_cast<int>(std::min<long long>(n, last * grain));
}

int ThreadPool::chunk_count(int n, int grain) const {
  if (n <= 0) return 0;
  const long long units = (static_cast<long long>(n) + grain - 1) / grain;
  return static_cast<int>(std::min<long long>(threads_, units));
}

void ThreadPool::run_chunk(int index) {
  if (index >= chunks_) return;  // fewer chunks than threads: this one has nothing to do
  int begin = 0, end = 0;
  chunk(n_, grain_, chunks_, index, &begin, &end);
  if (begin < end) fn_(ctx_, begin, end);
}

void ThreadPool::run(int n, int grain, RangeFn fn, void* ctx) {
  assert(grain >= 1);
  const int chunks = chunk_count(n, grain);
  if (chunks == 0) return;
  if (chunks == 1) {  // also every call of a 1-thread pool: no synchronisation at all
    fn(ctx, 0, n);
    return;
  }
  fn_ = fn;
  ctx_ = ctx;
  n_ = n;
  grain_ = grain;
  chunks_ = chunks;
  pending_.store(threads_ - 1, std::memory_order_relaxed);
  {
    // Under the mutex, so a worker that checked generation_ and is about to sleep cannot miss it.
    std::lock_guard<std::mutex> lock(mutex_);
    generation_.fetch_add(1, std::memory_order_release);
  }
  start_cv_.notify_all();

  run_chunk(0);

  for (int i = 0; i < kSpinIterations && pending_.load(std::memory_order_acquire) != 0; ++i) cpu_relax();
  if (pending_.load(std::memory_order_acquire) != 0) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [this] { return pending_.load(std::memory_order_acquire) == 0; });
  }
}

void ThreadPool::worker_main(int index) {
  uint64_t seen = 0;
  for (;;) {
    for (int i = 0; i < kSpinIterations && generation_.load(std::memory_order_acquire) == seen; ++i) cpu_relax();
    if (generation_.load(std::memory_order_acquire) == seen) {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return generation_.load(std::memory_order_acquire) != seen; });
    }
    seen = generation_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_relaxed)) return;
    run_chunk(index);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      // The last one wakes the caller; under the mutex for the same reason as above.
      std::lock_guard<std::mutex> lock(mutex_);
      done_cv_.notify_one();
    }
  }
}

}  // namespace xfeat
