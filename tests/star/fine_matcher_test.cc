// The generated fine_matcher (five f32_linear calls on the packed weights: generic, or NEON in an
// aarch64 build) against a naive double-precision MLP built from its own layer descriptors, on row
// counts around the kernels' 8-row block and the matcher's chunk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "runtime/kernels/weight_layout.h"
#include "runtime/threads/thread_pool.h"
#include "xfeat_model.h"

namespace xfeat {
namespace {

// y = act(x W^T + b) layer by layer in double; also the bound |b| + sum |w x| per output, for
// the tolerance.
void naive_mlp(const FineMatcherDesc& mlp, int rows, const std::vector<float>& in, std::vector<double>* out,
               std::vector<double>* magnitude) {
  std::vector<double> x(in.begin(), in.end()), xm(in.size());
  for (size_t k = 0; k < in.size(); ++k) xm[k] = std::fabs(in[k]);
  for (int l = 0; l < mlp.layer_count; ++l) {
    const LinearLayerDesc& L = mlp.layers[l];
    std::vector<double> y(static_cast<size_t>(rows) * L.out_dim), ym(y.size());
    for (int r = 0; r < rows; ++r)
      for (int o = 0; o < L.out_dim; ++o) {
        double sum = L.bias[o], mag = std::fabs(L.bias[o]);
        for (int i = 0; i < L.in_dim; ++i) {
          const double w = kernels::packed_linear_weight(L.layout, L.out_dim, L.in_dim, L.weights, o, i);
          sum += w * x[static_cast<size_t>(r) * L.in_dim + i];
          mag += std::fabs(w) * xm[static_cast<size_t>(r) * L.in_dim + i];
        }
        if (L.relu) sum = std::max(sum, 0.0);
        y[static_cast<size_t>(r) * L.out_dim + o] = sum;
        ym[static_cast<size_t>(r) * L.out_dim + o] = mag;
      }
    x.swap(y);
    xm.swap(ym);
  }
  *out = x;
  *magnitude = xm;
}

TEST(FineMatcher, GeneratedShape) {
  const FineMatcherDesc& mlp = model::fine_matcher();
  ASSERT_TRUE(mlp.available);
  ASSERT_EQ(mlp.layer_count, 5);
  const int dims[] = {128, 512, 512, 512, 512, 64};
  for (int l = 0; l < 5; ++l) {
    EXPECT_EQ(mlp.layers[l].in_dim, dims[l]);
    EXPECT_EQ(mlp.layers[l].out_dim, dims[l + 1]);
    EXPECT_EQ(mlp.layers[l].relu, l < 4);
  }
  EXPECT_EQ(mlp.input_dim, 128);
  EXPECT_EQ(mlp.output_dim, 64);
  EXPECT_EQ(mlp.hidden_dim, 512);
}

TEST(FineMatcher, RunMatchesNaiveMlp) {
  const FineMatcherDesc& mlp = model::fine_matcher();
  ASSERT_TRUE(mlp.available);
  std::mt19937 rng(7767517);
  // Raw dense descriptors are O(1) with a few larger components.
  std::normal_distribution<float> dist(0.0f, 1.0f);
  ThreadPool pool(3);  // rows split over threads: the same numbers as one call
  for (int rows : {1, 7, 9, 128}) {
    std::vector<float> in(static_cast<size_t>(rows) * mlp.input_dim);
    for (float& v : in) v = dist(rng);
    std::vector<float> ping(static_cast<size_t>(rows) * mlp.hidden_dim), pong(ping.size());
    std::vector<float> out(static_cast<size_t>(rows) * mlp.output_dim + 1, -12345.0f);
    mlp.run(rows, in.data(), ping.data(), pong.data(), out.data(), pool);
    std::vector<float> single(out.size(), -12345.0f);
    ThreadPool one(1);
    mlp.run(rows, in.data(), ping.data(), pong.data(), single.data(), one);
    EXPECT_EQ(single, out) << "thread count changed the result at rows " << rows;
    EXPECT_EQ(out.back(), -12345.0f) << "wrote past " << rows << " rows";
    std::vector<double> ref, mag;
    naive_mlp(mlp, rows, in, &ref, &mag);
    double worst = 0.0;
    for (size_t k = 0; k < ref.size(); ++k) {
      // float sums over 512 terms, five layers deep: relative to the magnitudes involved.
      ASSERT_NEAR(out[k], ref[k], 1e-5 * mag[k] + 1e-5) << "rows " << rows << " at " << k;
      worst = std::max(worst, std::fabs(out[k] - ref[k]));
    }
    std::printf("fine_matcher rows=%d: max |generated - naive double| = %.2e\n", rows, worst);
  }
}

}  // namespace
}  // namespace xfeat
