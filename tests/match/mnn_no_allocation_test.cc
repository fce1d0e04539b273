// match() must not touch the heap: the runtime allocates only at construction. The global
// allocation functions of this test binary are replaced by counting ones
// (tests/support/allocation_counter.h).
#include <gtest/gtest.h>

#include <vector>

#include "xfeat/mnn_matcher.h"
#include "runtime/threads/thread_pool.h"
#include "tests/match/random_descriptors.h"
#include "tests/support/allocation_counter.h"

namespace xfeat {
namespace {

using xfeat::testing::AllocationCounter;

TEST(MnnMatcher, MatchDoesNotAllocate) {
  constexpr int kCapacity = 2048;
  const std::vector<float> d0 = testing::random_unit_descriptors(1500, 1);
  const std::vector<float> d1 = testing::random_unit_descriptors(1700, 2);

  ThreadPool pool(3);  // the split over threads allocates nothing either
  AllocationCounter::start();
  MnnMatcher matcher(kCapacity, &pool);
  Matches out(kCapacity);
  AllocationCounter::stop();
  EXPECT_GT(AllocationCounter::count(), 0);  // the counter works

  AllocationCounter::start();
  for (float min_cossim : {MnnMatcher::kNoMinCossim, 0.1f}) {
    ASSERT_TRUE(matcher.match(d0.data(), 1500, d1.data(), 1700, &out, min_cossim).is_ok());
    ASSERT_TRUE(matcher.match(d1.data(), 1700, d0.data(), 1500, &out, min_cossim).is_ok());
  }
  const bool rejected = !matcher.match(d0.data(), kCapacity + 1, d1.data(), 10, &out).is_ok();  // errors too
  AllocationCounter::stop();
  const long during = AllocationCounter::count();
  EXPECT_TRUE(rejected);
  EXPECT_EQ(during, 0) << "match() allocated " << during << " times";
}

}  // namespace
}  // namespace xfeat
