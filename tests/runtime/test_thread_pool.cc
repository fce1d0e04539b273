// ThreadPool: chunks cover [0, n) exactly once, on block boundaries, one per thread; many
// consecutive jobs (the graph's ~40 ops per frame) each end at the barrier.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "runtime/threads/thread_pool.h"

namespace xfeat {
namespace {

TEST(ThreadPool, ChunksCoverTheRangeOnGrainBoundaries) {
  for (int chunks = 1; chunks <= 4; ++chunks)
    for (int grain : {1, 4, 8, 16})
      for (int n : {1, 3, 4, 7, 8, 9, 24, 65, 360, 168960}) {
        int expected_begin = 0;
        for (int i = 0; i < chunks; ++i) {
          int b = -1, e = -1;
          ThreadPool::chunk(n, grain, chunks, i, &b, &e);
          EXPECT_EQ(b, expected_begin) << "n " << n << " grain " << grain << " chunk " << i << "/" << chunks;
          EXPECT_LE(b, e);
          if (e != n) {
            EXPECT_EQ(e % grain, 0) << "n " << n << " grain " << grain;
          }
          expected_begin = e;
        }
        EXPECT_EQ(expected_begin, n) << "n " << n << " grain " << grain << " chunks " << chunks;
      }
}

TEST(ThreadPool, ChunkCountIsThreadsOrUnits) {
  ThreadPool pool(4);
  EXPECT_EQ(pool.threads(), 4);
  EXPECT_EQ(pool.chunk_count(0, 8), 0);
  EXPECT_EQ(pool.chunk_count(4, 8), 1);    // block1.0's 4 output channels: one thread
  EXPECT_EQ(pool.chunk_count(24, 8), 3);   // 24 channels: three blocks of 8
  EXPECT_EQ(pool.chunk_count(65, 8), 4);
  EXPECT_EQ(ThreadPool(0).threads(), 1);
  EXPECT_GE(ThreadPool::hardware_threads(), 1);
}

TEST(ThreadPool, EveryIndexOnceAcrossManyJobs) {
  for (int threads = 1; threads <= 4; ++threads) {
    ThreadPool pool(threads);
    std::vector<std::atomic<int>> hits(1000);
    for (int job = 0; job < 500; ++job) {
      const int n = 1 + (job * 37) % 1000;
      pool.parallel_for(n, 1 + job % 9, [&](int b, int e) {
        for (int i = b; i < e; ++i) hits[i].fetch_add(1, std::memory_order_relaxed);
      });
      // The barrier: every chunk has finished when parallel_for returns.
      for (int i = 0; i < 1000; ++i) {
        ASSERT_EQ(hits[i].load(), i < n ? 1 : 0) << "threads " << threads << " job " << job << " index " << i;
        hits[i].store(0);
      }
    }
  }
}

TEST(ThreadPool, UsesItsThreads) {
  ThreadPool pool(4);
  std::mutex m;
  std::set<std::thread::id> ids;
  // Enough work per chunk that all four run; the caller runs the first chunk itself.
  for (int rep = 0; rep < 20 && ids.size() < 4; ++rep)
    pool.parallel_for(4, 1, [&](int, int) {
      std::lock_guard<std::mutex> lock(m);
      ids.insert(std::this_thread::get_id());
    });
  EXPECT_EQ(ids.size(), 4u);
  EXPECT_EQ(ids.count(std::this_thread::get_id()), 1u);
}

}  // namespace
}  // namespace xfeat
