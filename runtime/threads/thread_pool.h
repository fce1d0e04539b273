// A static pool of threads for the generated graph: the threads are created once, at
// construction, and each parallel_for splits [0, n) into one contiguous chunk per thread (the
// calling thread takes the first), runs them and returns when all are done (a barrier). Nothing
// is allocated after construction, so a frame at any thread count stays off the heap.
//
//   ThreadPool pool(4);                        // the caller and 3 workers
//   pool.parallel_for(out_c, 8, [&](int begin, int end) { conv(begin, end); });
//
// Chunk boundaries are multiples of `grain` (except n itself), and they depend only on n, grain
// and the thread count, never on timing: with kernels whose result for an element does not depend
// on which call computes it (the graph's output-channel and row splits), results are bit-identical
// at every thread count.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace xfeat {

class ThreadPool {
 public:
  // `threads` in total, the calling thread included; below 1 means 1 (no worker thread).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return threads_; }

  // All cores of this machine (std::thread::hardware_concurrency), at least 1.
  static int hardware_threads();

  // Calls fn(begin, end) on disjoint chunks covering [0, n), at most one per thread, chunk
  // boundaries multiples of `grain` (>= 1); returns when every chunk has run. n <= 0 does nothing.
  // Not reentrant: fn must not call parallel_for on the same pool.
  template <class F>
  void parallel_for(int n, int grain, F&& fn) {
    using Fn = std::remove_reference_t<F>;
    run(n, grain, [](void* ctx, int begin, int end) { (*static_cast<Fn*>(ctx))(begin, end); },
        const_cast<void*>(static_cast<const void*>(&fn)));
  }

  // The chunk `index` of `chunks` that parallel_for gives a thread: [*begin, *end).
  static void chunk(int n, int grain, int chunks, int index, int* begin, int* end);
  // How many chunks parallel_for makes of n at this grain: min(threads, ceil(n / grain)).
  int chunk_count(int n, int grain) const;

 private:
  using RangeFn = void (*)(void* ctx, int begin, int end);
  void run(int n, int grain, RangeFn fn, void* ctx);
  void worker_main(int index);
  void run_chunk(int index);

  const int threads_;
  std::vector<std::thread> workers_;

  // The current job, written by the caller before it bumps generation_.
  RangeFn fn_ = nullptr;
  void* ctx_ = nullptr;
  int n_ = 0, grain_ = 1, chunks_ = 0;

  std::mutex mutex_;
  std::condition_variable start_cv_;  // workers sleep here between jobs
  std::condition_variable done_cv_;   // the caller sleeps here until pending_ is 0
  std::atomic<uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
};

// pool->parallel_for(n, grain, fn), or fn(0, n) on the calling thread when there is no pool: for
// the components that take an optional pool (nullptr: the calling thread only).
template <class F>
void parallel_for_or_inline(ThreadPool* pool, int n, int grain, F&& fn) {
  if (pool != nullptr)
    pool->parallel_for(n, grain, fn);
  else if (n > 0)
    fn(0, n);
}

}  // namespace xfeat
