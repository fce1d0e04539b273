// update() must not touch the heap: the runtime allocates only at construction. The global
// allocation functions of this test binary are replaced by counting ones. Every mode and
// verification model runs several frames, with points appearing and disappearing.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "runtime/track/tracker.h"
#include "tests/track/synthetic_sequence.h"

// GCC sees the replaced operator new inlined next to the replaced delete's free() and warns about
// a mismatch; here both sides are malloc/free by construction.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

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

constexpr int kCapacity = 1024;
constexpr int kFrames = 6;

struct Case {
  TrackingMode mode;
  GeometryModel verification;
};

class TrackerNoAllocation : public ::testing::TestWithParam<Case> {};

TEST_P(TrackerNoAllocation, UpdateDoesNotAllocate) {
  // Frames made beforehand: the generator allocates, the tracker must not.
  testing::SyntheticSequence seq(800, 11);
  std::vector<Features> frames(kFrames, Features(kCapacity));
  std::vector<int> point_of;
  for (int t = 0; t < kFrames; ++t) {
    const Eigen::Matrix3d h = testing::make_homography(0.02 * t, 1.0 + 0.01 * t, 3.0 * t, -2.0 * t, 1e-5 * t, 0.0);
    seq.frame(h, [t](int p) { return (p + t) % 7 != 0; }, 0.01f, &frames[t], &point_of);
  }

  TrackerOptions options;
  options.capacity = kCapacity;
  options.mode = GetParam().mode;
  options.verification = GetParam().verification;
  options.ransac.confidence = 1.0;  // the whole budget: every code path of the loop runs
  options.ransac.max_iterations = 50;
  const long before_construction = g_allocations.load();
  Tracker tracker(options);
  TrackFrame out(kCapacity);
  EXPECT_GT(g_allocations.load(), before_construction);  // the counter works

  const long before = g_allocations.load();
  int matched = 0;
  for (int t = 0; t < kFrames; ++t) {
    ASSERT_TRUE(tracker.update(frames[t], &out).is_ok());
    matched += out.count;
  }
  if (options.mode == TrackingMode::kReferenceFrame) {
    ASSERT_TRUE(tracker.set_reference(frames[2]).is_ok());
  }
  ASSERT_TRUE(tracker.update(frames[4], &out).is_ok());
  tracker.reset();
  ASSERT_TRUE(tracker.update(frames[1], &out).is_ok());
  const long during = g_allocations.load() - before;
  EXPECT_GT(matched, 500 * (kFrames - 1));
  EXPECT_EQ(during, 0) << "update() allocated " << during << " times";
}

INSTANTIATE_TEST_SUITE_P(
    Modes, TrackerNoAllocation,
    ::testing::Values(Case{TrackingMode::kPreviousFrame, GeometryModel::kNone},
                      Case{TrackingMode::kPreviousFrame, GeometryModel::kHomography},
                      Case{TrackingMode::kPreviousFrame, GeometryModel::kFundamental8Point},
                      Case{TrackingMode::kPreviousFrame, GeometryModel::kFundamental7Point},
                      Case{TrackingMode::kReferenceFrame, GeometryModel::kHomography}));

}  // namespace
}  // namespace xfeat
