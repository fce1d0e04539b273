// XFeat* never touches the heap after construction: DenseExtractor::extract and
// StarMatcher::match on a real-sized pair, and StarReferenceTracker taking a reference and tracking
// a frame to it, counted by the replaced allocation functions.
#include <gtest/gtest.h>

#include "runtime/star/dense_extractor.h"
#include "runtime/star/star_matcher.h"
#include "runtime/star/star_reference_tracker.h"
#include "tests/star/test_frame.h"
#include "tests/support/allocation_counter.h"
#include "xfeat_model.h"

namespace xfeat {
namespace {

using testing::AllocationCounter;

TEST(StarNoAllocation, ExtractMatchAndTrackDoNotAllocate) {
  ASSERT_EQ(AllocationCounter::probe(), 2) << "the allocation counter is not in effect";
  const StarModelDesc model = model::default_star_model();
  DenseExtractor extractor(model);
  StarMatcher matcher(*model.fine_matcher, extractor.capacity(), &extractor.pool());
  StarReferenceTracker tracker(*model.fine_matcher, extractor.capacity(), &extractor.pool());
  DenseFeatures a(extractor.capacity()), b(extractor.capacity());
  StarMatches matches(extractor.capacity());
  TrackFrame tracks(tracker.capacity());
  const image::GrayImage f0 = testing::textured_frame(extractor.frame_width(), extractor.frame_height(), 1);
  const image::GrayImage f1 = testing::textured_frame(extractor.frame_width(), extractor.frame_height(), 2);

  AllocationCounter::start();
  Status s = extractor.extract(image::view_of(f0), &a);
  if (s) s = extractor.extract(image::view_of(f1), &b);
  if (s) s = matcher.match(a, b, &matches);
  if (s) s = matcher.match(b, a, &matches);
  // Tracking: the reference's points are copied into storage the constructor reserved.
  if (s) s = tracker.set_reference(a);
  if (s) s = tracker.update(b, &tracks);
  const bool rejected = !extractor.extract(image::GrayView{f0.pixels.data(), 10, 10, 10}, &a).is_ok();  // errors too
  AllocationCounter::stop();
  ASSERT_TRUE(s.is_ok()) << s.message();
  EXPECT_TRUE(rejected);
  EXPECT_GT(matcher.coarse_matches(), 0);
  EXPECT_GT(tracks.count, 0);
  EXPECT_EQ(AllocationCounter::count(), 0) << "XFeat* allocated " << AllocationCounter::count() << " times";
}

}  // namespace
}  // namespace xfeat
