// The matcher on the golden descriptors of the three golden pairs against the reference's MNN
// matches (mnn_matches.npy, indices into A's and B's golden keypoints): equal as sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <set>
#include <string>
#include <utility>

#include "platform/io/npy.h"
#include "xfeat/mnn_matcher.h"
#include "tests/support/shared_data.h"

namespace xfeat {
namespace {

constexpr int kCapacity = 4096;

struct GoldenPair {
  const char* a;
  const char* b;
};

class MnnGolden : public ::testing::TestWithParam<GoldenPair> {};

TEST_P(MnnGolden, EqualsReferenceMatchesAsSets) {
  const GoldenPair pair = GetParam();
  const std::string a = pair.a, b = pair.b;
  XFEAT_REQUIRE_SHARED(a_path, "golden/" + a + "/descriptors.npy");
  XFEAT_REQUIRE_SHARED(b_path, "golden/" + b + "/descriptors.npy");
  XFEAT_REQUIRE_SHARED(matches_path, "golden/" + a + "__" + b + "/mnn_matches.npy");

  io::NpyArray da, db, golden;
  ASSERT_TRUE(io::read_npy(a_path, &da).is_ok());
  ASSERT_TRUE(io::read_npy(b_path, &db).is_ok());
  ASSERT_TRUE(io::read_npy(matches_path, &golden).is_ok());
  ASSERT_EQ(da.shape.size(), 2u);
  ASSERT_EQ(db.shape.size(), 2u);
  ASSERT_EQ(da.shape[1], kDescriptorDim);
  ASSERT_EQ(db.shape[1], kDescriptorDim);
  ASSERT_EQ(golden.shape.size(), 2u);
  ASSERT_EQ(golden.shape[1], 2);
  ASSERT_FALSE(golden.is_float);
  const int na = static_cast<int>(da.shape[0]), nb = static_cast<int>(db.shape[0]);

  MnnMatcher matcher(kCapacity);
  Matches out(kCapacity);
  ASSERT_TRUE(matcher.match(da.f32.data(), na, db.f32.data(), nb, &out).is_ok());

  std::set<std::pair<int, int>> expected, got;
  for (int64_t k = 0; k < golden.shape[0]; ++k) expected.emplace(golden.i32[2 * k], golden.i32[2 * k + 1]);
  for (int k = 0; k < out.count; ++k) got.emplace(out.pairs[k].i0, out.pairs[k].i1);
  int common = 0;
  for (const auto& m : got) common += static_cast<int>(expected.count(m));
  std::cout << "[ golden   ] " << a << "__" << b << ": " << na << " x " << nb << " descriptors, reference "
            << expected.size() << " matches, ours " << got.size() << ", common " << common << " ("
            << 100.0 * common / std::max<size_t>(expected.size(), 1) << "%)\n";
  EXPECT_EQ(got, expected);
  for (int k = 1; k < out.count; ++k) EXPECT_LT(out.pairs[k - 1].i0, out.pairs[k].i0);  // ascending i0
}

INSTANTIATE_TEST_SUITE_P(GoldenPairs, MnnGolden,
                         ::testing::Values(GoldenPair{"graffiti_1", "graffiti_2"}, GoldenPair{"tum_00", "tum_05"},
                                           GoldenPair{"scannet_a", "scannet_b"}),
                         [](const ::testing::TestParamInfo<GoldenPair>& param_info) {
                           return std::string(param_info.param.a) + "__" + param_info.param.b;
                         });

}  // namespace
}  // namespace xfeat
