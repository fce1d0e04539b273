// AreaResizer::resize() must not touch the heap: the tables are built by the constructor. This
// file replaces the allocation functions of the test_image binary with counting versions
// (tests/support/allocation_counter.h).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "runtime/image/resize_area.h"
#include "tests/support/allocation_counter.h"

namespace xfeat::image {
namespace {

using xfeat::testing::AllocationCounter;

TEST(ResizeAreaNoAllocation, CounterSeesTheConstructorsTables) {
  // Guards the test below: if the counting malloc were not in effect, zero would prove nothing.
  AllocationCounter::start();
  AreaResizer resizer(640, 480, 480, 360);
  AllocationCounter::stop();
  EXPECT_GT(AllocationCounter::count(), 0);
}

TEST(ResizeAreaNoAllocation, ResizeDoesNotAllocate) {
  // One size pair per method: copy, integer box, fractional box, enlarging.
  const int sizes[][4] = {
      {64, 48, 64, 48}, {64, 48, 32, 24}, {640, 480, 480, 360}, {48, 36, 64, 48}};
  for (const auto& s : sizes) {
    std::vector<uint8_t> src(static_cast<size_t>(s[0]) * s[1], 77),
        dst(static_cast<size_t>(s[2]) * s[3]);
    AreaResizer resizer(s[0], s[1], s[2], s[3]);
    AllocationCounter::start();
    const Status st = resizer.resize(GrayView{src.data(), s[0], s[1], s[0]}, dst.data(), s[2]);
    AllocationCounter::stop();
    ASSERT_TRUE(st.is_ok()) << st.message();
    EXPECT_EQ(AllocationCounter::count(), 0) << s[0] << "x" << s[1] << " -> " << s[2] << "x" << s[3];
  }
}

}  // namespace
}  // namespace xfeat::image
