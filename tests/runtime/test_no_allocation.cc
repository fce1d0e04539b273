// extract() must not touch the heap after construction: this binary replaces the global
// allocation functions (operator new/delete and malloc's family) with counting versions
// (tests/support/allocation_counter.h) and counts over frames at each of 1 to 4 threads.
// Expected: 0.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "xfeat/extractor.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/emulation.h"
#include "xfeat_model.h"

namespace xfeat {
namespace {

using xfeat::testing::AllocationCounter;

// At every thread count: the pool's threads are made with the extractor, and a frame only hands
// them ranges (no task objects, no per-frame buffers). 5 frames per count, 20 in all; under
// emulation 2 per count (the first frame after construction and one more), 8 in all.
TEST(Extractor, NoHeapAllocationPerFrameAtAnyThreadCount) {
  // The counter itself is checked first, so a silent interposition failure cannot pass.
  ASSERT_EQ(AllocationCounter::probe(), 2) << "allocation counting does not work in this binary";

  for (int threads = 1; threads <= 4; ++threads) {
    ExtractorOptions options;
    options.threads = threads;
    Extractor extractor(model::default_graph(), options);
    ASSERT_EQ(extractor.threads(), threads);
    Features features;
    std::vector<uint8_t> frame(static_cast<size_t>(extractor.frame_width()) * extractor.frame_height());
    for (size_t i = 0; i < frame.size(); ++i) frame[i] = static_cast<uint8_t>((i * 2654435761u) >> 24);

    const int frames = testing::frames_for_run(5, 2);
    AllocationCounter::start();
    int keypoints = 0;
    for (int i = 0; i < frames; ++i) {
      frame[i] ^= 0xff;  // frames differ, as from a camera
      Status s = extractor.extract(frame.data(), extractor.frame_width(), features);
      if (!s) break;
      keypoints += features.count;
    }
    AllocationCounter::stop();
    EXPECT_EQ(AllocationCounter::count(), 0) << "heap allocations during " << frames << " extract() calls on "
                                             << threads << " threads";
    EXPECT_GT(keypoints, 0) << threads << " threads";
  }
}

}  // namespace
}  // namespace xfeat
