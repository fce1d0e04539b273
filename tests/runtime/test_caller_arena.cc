// Extractor in the caller's arena (Extractor(graph, arena, bytes)): the same keypoints, scores
// and descriptors as with its own arena, no arena-sized allocation at construction and none at
// all per frame; an arena too small or misaligned is an initialization_status(), not a crash.
// Its own binary: it replaces the global allocation functions (tests/support/allocation_counter.h).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "tests/support/allocation_counter.h"
#include "xfeat/extractor.h"
#include "xfeat_model.h"

namespace xfeat {
namespace {

using xfeat::testing::AllocationCounter;

std::vector<uint8_t> test_frame(const Extractor& e) {
  std::vector<uint8_t> frame(static_cast<size_t>(e.frame_width()) * e.frame_height());
  for (size_t i = 0; i < frame.size(); ++i) frame[i] = static_cast<uint8_t>((i * 2654435761u) >> 24);
  return frame;
}

struct AlignedArena {
  explicit AlignedArena(size_t n) : bytes(n), data(static_cast<uint8_t*>(::operator new[](n, std::align_val_t(64)))) {}
  ~AlignedArena() { ::operator delete[](data, std::align_val_t(64)); }
  size_t bytes;
  uint8_t* data;
};

TEST(CallerArena, TheGeneratedModelNamesItsArena) {
  EXPECT_EQ(model::kDefaultArenaBytes, model::default_graph().arena_bytes);
  EXPECT_EQ(model::kArenaAlignment, model::default_graph().arena_alignment);
}

TEST(CallerArena, SameFeaturesAsTheOwnedArenaWithoutAllocating) {
  ASSERT_EQ(AllocationCounter::probe(), 2) << "allocation counting does not work in this binary";
  ExtractorOptions options;
  options.threads = 2;
  Extractor owned(model::default_graph(), options);
  ASSERT_TRUE(owned.initialization_status()) << owned.initialization_status().message();
  const std::vector<uint8_t> frame = test_frame(owned);
  Features expected;
  ASSERT_TRUE(owned.extract(frame.data(), owned.frame_width(), expected));

  AlignedArena arena(model::kDefaultArenaBytes);
  AllocationCounter::start();
  Extractor guest(model::default_graph(), arena.data, arena.bytes, options);
  AllocationCounter::stop();
  ASSERT_TRUE(guest.initialization_status()) << guest.initialization_status().message();
  EXPECT_FALSE(guest.owns_arena());
  EXPECT_LT(AllocationCounter::largest(), model::kDefaultArenaBytes) << "the caller's arena was allocated again";

  Features got;
  AllocationCounter::start();
  const Status s = guest.extract(frame.data(), guest.frame_width(), got);
  AllocationCounter::stop();
  ASSERT_TRUE(s) << s.message();
  EXPECT_EQ(AllocationCounter::count(), 0) << "heap allocations during extract() on the caller's arena";
  EXPECT_EQ(guest.dense(model::default_graph().heatmap),
            reinterpret_cast<const float*>(arena.data + model::default_graph().heatmap.offset));

  ASSERT_EQ(got.count, expected.count);
  ASSERT_GT(got.count, 0);
  EXPECT_EQ(std::memcmp(got.xy.data(), expected.xy.data(), sizeof(float) * 2 * got.count), 0);
  EXPECT_EQ(std::memcmp(got.scores.data(), expected.scores.data(), sizeof(float) * got.count), 0);
  EXPECT_EQ(
      std::memcmp(got.descriptors.data(), expected.descriptors.data(), sizeof(float) * kDescriptorDim * got.count), 0);
}

TEST(CallerArena, TooSmallIsAStatus) {
  AlignedArena arena(model::kDefaultArenaBytes - 64);
  Extractor e(model::default_graph(), arena.data, arena.bytes);
  const Status& s = e.initialization_status();
  ASSERT_FALSE(s);
  EXPECT_NE(std::string(s.message()).find("too small"), std::string::npos) << s.message();
  EXPECT_NE(std::string(s.message()).find(std::to_string(model::kDefaultArenaBytes)), std::string::npos) << s.message();
  const std::vector<uint8_t> frame = test_frame(e);
  Features f;
  const Status extracted = e.extract(frame.data(), e.frame_width(), f);
  ASSERT_FALSE(extracted);
  EXPECT_STREQ(extracted.message(), s.message());
}

TEST(CallerArena, MisalignedOrMissingIsAStatus) {
  AlignedArena arena(model::kDefaultArenaBytes + 64);
  Extractor misaligned(model::default_graph(), arena.data + 4, arena.bytes - 4);
  ASSERT_FALSE(misaligned.initialization_status());
  EXPECT_NE(std::string(misaligned.initialization_status().message()).find("aligned"), std::string::npos);
  Extractor missing(model::default_graph(), nullptr, 0);
  EXPECT_FALSE(missing.initialization_status());
}

TEST(CallerArena, KeypointCapacityIsARunTimeOption) {
  ExtractorOptions options;
  options.capacity = 100;
  options.top_k = 100;
  Extractor e(model::default_graph(), options);
  ASSERT_TRUE(e.initialization_status());
  const std::vector<uint8_t> frame = test_frame(e);
  Features f(100);
  ASSERT_TRUE(e.extract(frame.data(), e.frame_width(), f));
  EXPECT_LE(f.count, 100);
  options.capacity = 0;
  EXPECT_FALSE(Extractor(model::default_graph(), options).initialization_status());
}

}  // namespace
}  // namespace xfeat
