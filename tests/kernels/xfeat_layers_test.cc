// The generic convolutions at XFeat's real layer shapes against the naive reference, and (disabled
// by default) their single-thread time for one 480x352 frame:
//   test_kernels --gtest_also_run_disabled_tests --gtest_filter='XFeatConvTiming.*'
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "codegen/model/xfeat_architecture.h"
#include "runtime/kernels/generic/kernels.h"
#include "tests/kernels/conv_tester.h"
#include "tests/kernels/kernel_test_data.h"

namespace xfeat::kernels {
namespace {

using namespace xfeat::kernels::testing;

// A convolution of the backbone with the input size it sees.
struct XFeatConvLayer {
  std::string name;
  int kernel;  // 1 or 3
  int stride;  // 1 or 2
  int in_c, out_c;
  int in_h, in_w;
};

int out_size(const XFeatConvLayer& layer, int size) { return layer.stride == 2 ? (size + 1) / 2 : size; }

double multiply_adds(const XFeatConvLayer& layer) {
  return static_cast<double>(layer.kernel) * layer.kernel * layer.in_c * layer.out_c * out_size(layer, layer.in_h) *
         out_size(layer, layer.in_w);
}

// Every convolution of one XFeat forward pass on a 480x352 frame (the 360-row camera frame resized
// to a multiple of 32), in execution order: the shapes the kernels must get right and fast.
// Totals 0.72 GMAC. The sizes follow the strides, except that skip1.1 runs on the 4x4-pooled
// frame (block1's output size) and block_fusion and the heads at block3's output size (1/8).
const std::vector<XFeatConvLayer>& xfeat_conv_layers() {
  static const std::vector<XFeatConvLayer> layers = [] {
    std::vector<XFeatConvLayer> out;
    int h = 352, w = 480, eighth_h = 0, eighth_w = 0;
    for (const codegen::LayerSpec& spec : codegen::backbone_layers()) {
      if (spec.name == "block_fusion.0") {
        h = eighth_h;
        w = eighth_w;
      }
      out.push_back({spec.name, spec.kernel, spec.stride, spec.in_c, spec.out_c, h, w});
      h = out_size(out.back(), h);
      w = out_size(out.back(), w);
      if (spec.name == "block3.2") {
        eighth_h = h;
        eighth_w = w;
      }
    }
    return out;
  }();
  return layers;
}

// One layer per distinct kernel and shape regime; the naive reference costs seconds per frame.
TEST(XFeatConvShapes, MatchReference) {
  for (const char* name : {"block1.0", "block1.1", "block1.3", "block2.0", "block3.0", "block3.1", "block3.2",
                           "block4.0", "block5.0", "block5.1", "block5.3", "keypoint_head.3", "heatmap_head.2"}) {
    const auto layer = std::find_if(xfeat_conv_layers().begin(), xfeat_conv_layers().end(),
                                    [&](const XFeatConvLayer& l) { return l.name == name; });
    ASSERT_NE(layer, xfeat_conv_layers().end()) << name;
    SCOPED_TRACE(name);
    ConvTester tester;
    tester.kernel_size(layer->kernel).stride(layer->stride).in_c(layer->in_c).out_c(layer->out_c).h(layer->in_h)
        .w(layer->in_w).relu();
    if (layer->kernel == 1) {
      tester.Test(f32_conv1x1__generic);
    } else {
      tester.Test(layer->stride == 1 ? f32_conv3x3s1p1__generic : f32_conv3x3s2p1__generic);
    }
    if (HasFatalFailure()) return;
  }
}

void run_layer(const XFeatConvLayer& layer, const float* in, const float* weights, const float* bias, float* out) {
  if (layer.kernel == 1) {
    f32_conv1x1__generic(layer.in_c, layer.in_h * layer.in_w, in, layer.out_c, weights, bias, out, 0.0f, INFINITY, 0,
                         layer.in_h * layer.in_w);
  } else if (layer.stride == 1) {
    f32_conv3x3s1p1__generic(layer.in_c, layer.in_h, layer.in_w, in, layer.out_c, weights, bias, out, 0.0f, INFINITY, 0,
                             layer.in_h);
  } else {
    f32_conv3x3s2p1__generic(layer.in_c, layer.in_h, layer.in_w, in, layer.out_c, weights, bias, out, 0.0f, INFINITY, 0,
                             (layer.in_h + 1) / 2);
  }
}

TEST(XFeatConvTiming, DISABLED_OneFrame) {
  constexpr int kRepeats = 20;  // best of: the machine's noise, not the kernel's
  std::mt19937 rng(kSeed);
  double total_ms = 0.0, total_mac = 0.0;
  std::printf("%-16s %-10s %9s %9s %9s\n", "layer", "kernel", "MMAC", "ms", "GMAC/s");
  for (const XFeatConvLayer& layer : xfeat_conv_layers()) {
    std::vector<float> in(static_cast<size_t>(layer.in_c) * layer.in_h * layer.in_w);
    std::vector<float> weights(static_cast<size_t>(layer.out_c) * layer.in_c * layer.kernel * layer.kernel);
    std::vector<float> bias(layer.out_c);
    const int out_h = out_size(layer, layer.in_h), out_w = out_size(layer, layer.in_w);
    std::vector<float> out(static_cast<size_t>(layer.out_c) * out_h * out_w);
    fill_uniform(in.data(), in.size(), 0.0f, 1.0f, rng);
    fill_uniform(weights.data(), weights.size(), -0.1f, 0.1f, rng);
    fill_uniform(bias.data(), bias.size(), -0.1f, 0.1f, rng);
    double best_ms = INFINITY;
    for (int r = 0; r < kRepeats; ++r) {
      const auto start = std::chrono::steady_clock::now();
      run_layer(layer, in.data(), weights.data(), bias.data(), out.data());
      const auto stop = std::chrono::steady_clock::now();
      best_ms = std::min(best_ms, std::chrono::duration<double, std::milli>(stop - start).count());
    }
    const double mac = multiply_adds(layer);
    total_ms += best_ms;
    total_mac += mac;
    char kernel[16];
    std::snprintf(kernel, sizeof(kernel), "%dx%ds%d", layer.kernel, layer.kernel, layer.stride);
    std::printf("%-16s %-10s %9.2f %9.3f %9.2f\n", layer.name.c_str(), kernel, mac / 1e6, best_ms, mac / best_ms / 1e6);
  }
  std::printf("%-16s %-10s %9.2f %9.3f %9.2f\n", "total", "", total_mac / 1e6, total_ms, total_mac / total_ms / 1e6);
}

}  // namespace
}  // namespace xfeat::kernels
