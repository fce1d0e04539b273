// select() must not touch the heap: the runtime allocates only at construction. The global
// allocation functions of this test binary are replaced by counting ones
// (tests/support/allocation_counter.h).
#include <gtest/gtest.h>

#include <vector>

#include "runtime/postprocess/sparse_keypoints.h"
#include "tests/support/allocation_counter.h"

namespace xfeat {
namespace {

using xfeat::testing::AllocationCounter;

TEST(SparseKeypointSelector, SelectDoesNotAllocate) {
  constexpr int kW = 480, kH = 352, kCapacity = 4096;
  const int cells = (kW / kCellSize) * (kH / kCellSize);
  // A dense, textured heatmap: many candidates, so NMS, scoring, sort and sampling all run.
  std::vector<float> heat(kW * kH), reliability(cells, 0.8f), descriptors(kDescriptorDim * cells, 0.125f);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) heat[y * kW + x] = 0.06f + 0.001f * ((x * 7 + y * 13) % 29);
  std::vector<float> xy(2 * kCapacity), scores(kCapacity), out(kDescriptorDim * kCapacity);

  AllocationCounter::start();
  SparseKeypointSelector selector(kW, kH, kCapacity);
  AllocationCounter::stop();
  EXPECT_GT(AllocationCounter::count(), 0);  // the counter works

  const SparseMaps maps{heat.data(), reliability.data(), descriptors.data(), kW, kH};
  AllocationCounter::start();
  const int n = selector.select(maps, 0.05f, kCapacity, 1.0f, 1.0f, xy.data(), scores.data(), out.data());
  AllocationCounter::stop();
  const long during = AllocationCounter::count();
  EXPECT_GT(n, 1000);
  EXPECT_EQ(during, 0) << "select() allocated " << during << " times";
}

}  // namespace
}  // namespace xfeat
