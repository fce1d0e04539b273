// The greedy arena planner: a hand-worked plan, properties on random lifetimes, a scratch that is
// too small, and the real XFeat graph at 480x360.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "codegen/graph/graph.h"
#include "codegen/planner/arena_planner.h"
#include "codegen/planner/plan_graph.h"

namespace xfeat::codegen {
namespace {

struct Lifetime {
  size_t size;
  int first, last;
};

size_t max_live_bytes(const std::vector<Lifetime>& buffers) {
  int last_op = 0;
  for (const auto& b : buffers) last_op = std::max(last_op, b.last);
  size_t peak = 0;
  for (int op = 0; op <= last_op; ++op) {
    size_t live = 0;
    for (const auto& b : buffers)
      if (b.first <= op && op <= b.last) live += b.size;
    peak = std::max(peak, live);
  }
  return peak;
}

TEST(GreedyArenaPlanner, HandWorkedPlan) {
  // By decreasing size: D at 0; B (dead before D) at 0; A overlaps B so goes above it at 20;
  // C overlaps B and D, so it goes above D at 30. Arena 40 = the peak at op 3 (C + D).
  alignas(8) unsigned char scratch[8 * GreedyArenaPlanner::kPerBufferBytes];
  GreedyArenaPlanner planner(scratch, sizeof scratch, 1);
  ASSERT_TRUE(planner.add_buffer(10, 0, 1));  // A
  ASSERT_TRUE(planner.add_buffer(20, 1, 2));  // B
  ASSERT_TRUE(planner.add_buffer(10, 2, 3));  // C
  ASSERT_TRUE(planner.add_buffer(30, 3, 4));  // D
  const size_t expected[] = {20, 0, 30, 0};
  for (int i = 0; i < 4; ++i) {
    size_t offset = 0;
    ASSERT_TRUE(planner.offset_of(i, &offset));
    EXPECT_EQ(offset, expected[i]) << "buffer " << i;
  }
  EXPECT_EQ(planner.arena_bytes(), 40u);
  EXPECT_FALSE(planner.any_buffers_overlap());
}

TEST(GreedyArenaPlanner, AlignsOffsets) {
  alignas(8) unsigned char scratch[4 * GreedyArenaPlanner::kPerBufferBytes];
  GreedyArenaPlanner planner(scratch, sizeof scratch, 64);
  planner.add_buffer(100, 0, 1);
  planner.add_buffer(10, 0, 1);
  size_t offset = 0;
  planner.offset_of(1, &offset);
  EXPECT_EQ(offset, 128u);
  EXPECT_EQ(planner.arena_bytes(), 192u);
}

TEST(GreedyArenaPlanner, RejectsWhenScratchIsFull) {
  alignas(8) unsigned char scratch[2 * GreedyArenaPlanner::kPerBufferBytes];
  GreedyArenaPlanner planner(scratch, sizeof scratch, 1);
  EXPECT_EQ(planner.capacity(), 2);
  EXPECT_TRUE(planner.add_buffer(1, 0, 0));
  EXPECT_TRUE(planner.add_buffer(1, 0, 0));
  EXPECT_FALSE(planner.add_buffer(1, 0, 0));
  EXPECT_FALSE(planner.add_buffer(1, 3, 2)) << "an empty lifetime is refused";
  EXPECT_EQ(planner.buffer_count(), 2);
  size_t offset;
  EXPECT_FALSE(planner.offset_of(2, &offset));
}

TEST(GreedyArenaPlanner, RandomLifetimesNeverOverlapAndAreDeterministic) {
  std::mt19937 rng(7767517);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 40);
    std::vector<Lifetime> buffers;
    for (int i = 0; i < n; ++i) {
      const int first = static_cast<int>(rng() % 30);
      buffers.push_back({1 + rng() % 5000, first, first + static_cast<int>(rng() % 8)});
    }
    std::vector<size_t> offsets[2];
    size_t arena = 0;
    for (int run = 0; run < 2; ++run) {
      std::vector<unsigned char> scratch(n * GreedyArenaPlanner::kPerBufferBytes);
      GreedyArenaPlanner planner(scratch.data(), scratch.size(), 16);
      for (const auto& b : buffers) ASSERT_TRUE(planner.add_buffer(b.size, b.first, b.last));
      ASSERT_FALSE(planner.any_buffers_overlap()) << "trial " << trial;
      for (int i = 0; i < n; ++i) {
        size_t o;
        planner.offset_of(i, &o);
        offsets[run].push_back(o);
      }
      arena = planner.arena_bytes();
    }
    EXPECT_EQ(offsets[0], offsets[1]) << "trial " << trial << ": plan is not deterministic";
    // Independent check of the placement, not trusting any_buffers_overlap().
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        const bool live_together = buffers[a].first <= buffers[b].last && buffers[b].first <= buffers[a].last;
        const bool overlap = offsets[0][a] < offsets[0][b] + buffers[b].size &&
                             offsets[0][b] < offsets[0][a] + buffers[a].size;
        ASSERT_FALSE(live_together && overlap) << "trial " << trial << " buffers " << a << "," << b;
      }
    size_t sum = 0;
    for (const auto& b : buffers) sum += (b.size + 15) / 16 * 16;
    EXPECT_GE(arena, max_live_bytes(buffers)) << "trial " << trial;
    EXPECT_LE(arena, sum) << "trial " << trial;
  }
}

TEST(GreedyArenaPlanner, XFeatGraphAt480x360) {
  Graph g = build_xfeat_graph(480, 360);
  EXPECT_EQ(g.net_w, 480);
  EXPECT_EQ(g.net_h, 352);
  const size_t arena = plan_graph_arena(&g, 64);
  size_t sum = 0;
  for (const Buffer& b : g.buffers) sum += b.bytes();
  const size_t peak = peak_live_bytes(g);
  std::printf("XFeat 480x360: %zu buffers, sum %zu bytes, peak live %zu, arena %zu (%.2f%% above peak)\n",
              g.buffers.size(), sum, peak, arena, 100.0 * (double(arena) / double(peak) - 1.0));
  EXPECT_GE(arena, peak);
  EXPECT_LT(arena, sum / 2) << "liveness should at least halve the naive sum";
  EXPECT_LE(arena, 5000000u) << "issue acceptance: arena_bytes <= 5,000,000 at 480x360";

  // Re-derive with the planner directly to draw the ASCII timeline into the test log.
  std::vector<unsigned char> scratch(g.buffers.size() * GreedyArenaPlanner::kPerBufferBytes);
  GreedyArenaPlanner planner(scratch.data(), scratch.size(), 64);
  for (const Buffer& b : g.buffers) planner.add_buffer(b.bytes(), b.first_op, b.last_op);
  EXPECT_EQ(planner.arena_bytes(), arena);
  EXPECT_FALSE(planner.any_buffers_overlap());
  planner.print_plan(stdout);
}

TEST(XFeatGraph, MacsMatchThePublishedNetwork) {
  const Graph g = build_xfeat_graph(480, 360);
  int64_t macs = 0;
  int convs = 0;
  for (const Op& op : g.ops) {
    macs += op.macs;
    convs += op.layer.empty() ? 0 : 1;
  }
  EXPECT_EQ(convs, 27);
  // ~0.72 GMAC for one 480x352 frame (issue: compute floor ~30 ms on a Cortex-A53).
  EXPECT_NEAR(macs / 1e9, 0.72, 0.02);
}

TEST(XFeatGraph, SizesRoundDownToMultiplesOf32) {
  const Graph g = build_xfeat_graph(640, 481);
  EXPECT_EQ(g.net_w, 640);
  EXPECT_EQ(g.net_h, 480);
  EXPECT_THROW(build_xfeat_graph(31, 100), std::exception);
}

}  // namespace
}  // namespace xfeat::codegen
