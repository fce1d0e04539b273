// Top-k order: that of torch.argsort(-scores, stable=True)[:k].
#include "runtime/postprocess/top_k.h"

#include <gtest/gtest.h>

#include <vector>

namespace xfeat {
namespace {

std::vector<int> top(const std::vector<float>& scores, int k) {
  std::vector<int> order(scores.size() + 1);
  const int n = select_top_k(scores.data(), static_cast<int>(scores.size()), k, order.data());
  order.resize(n);
  return order;
}

TEST(TopK, DescendingWithTiesInIndexOrder) {
  const std::vector<float> scores = {0.2f, 0.5f, 0.2f, 0.9f, 0.5f, 0.2f, 0.1f};
  EXPECT_EQ(top(scores, 7), (std::vector<int>{3, 1, 4, 0, 2, 5, 6}));
}

TEST(TopK, TruncationInsideATieKeepsTheEarliest) {
  const std::vector<float> scores = {0.2f, 0.5f, 0.2f, 0.9f, 0.5f, 0.2f, 0.1f};
  EXPECT_EQ(top(scores, 4), (std::vector<int>{3, 1, 4, 0}));
  EXPECT_EQ(top(scores, 2), (std::vector<int>{3, 1}));
}

TEST(TopK, ManyEqualScoresStayInIndexOrder) {
  // Large enough for introsort's partitioning to shuffle if the tie-break were missing.
  std::vector<float> scores(1000, 0.25f);
  for (int i = 0; i < 1000; i += 7) scores[i] = 0.75f;
  const std::vector<int> order = top(scores, 300);
  ASSERT_EQ(order.size(), 300u);
  for (int i = 0; i < 143; ++i) EXPECT_EQ(order[i], 7 * i);  // 0, 7, ..., 994 come first
  int previous = -1;
  for (int i = 143; i < 300; ++i) {
    EXPECT_NE(order[i] % 7, 0);
    EXPECT_GT(order[i], previous);
    previous = order[i];
  }
}

TEST(TopK, KLargerThanNAndEmptyInputs) {
  EXPECT_EQ(top({0.3f, 0.4f}, 10), (std::vector<int>{1, 0}));
  EXPECT_TRUE(top({}, 10).empty());
  EXPECT_TRUE(top({0.3f}, 0).empty());
}

}  // namespace
}  // namespace xfeat
