// Textbook versions of the generic kernels for the tests: direct loops over the definition,
// double accumulation, no blocking or clipping tricks, so they can be checked by eye.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace xfeat::kernels::reference {

// Output extent of a k x k convolution with zero padding k/2 (PyTorch's floor rule).
inline int conv_out_size(int size, int kernel, int stride) { return (size + 2 * (kernel / 2) - kernel) / stride + 1; }

// NCHW convolution, weights OIHW, zero padding kernel/2; unclamped sums in double. Also returns,
// per output, |bias| + sum |w * x| (the scale of the rounding error a float kernel may make).
inline void conv2d(int in_c, int h, int w, const float* in, int out_c, int kernel, int stride,
                   const float* weights, const float* bias, std::vector<double>& out,
                   std::vector<double>& magnitude) {
  const int pad = kernel / 2;
  const int out_h = conv_out_size(h, kernel, stride);
  const int out_w = conv_out_size(w, kernel, stride);
  out.assign(static_cast<size_t>(out_c) * out_h * out_w, 0.0);
  magnitude.assign(out.size(), 0.0);
  for (int oc = 0; oc < out_c; ++oc) {
    for (int oy = 0; oy < out_h; ++oy) {
      for (int ox = 0; ox < out_w; ++ox) {
        double sum = bias[oc];
        double mag = std::abs(static_cast<double>(bias[oc]));
        for (int ic = 0; ic < in_c; ++ic) {
          for (int ky = 0; ky < kernel; ++ky) {
            for (int kx = 0; kx < kernel; ++kx) {
              const int iy = oy * stride + ky - pad;
              const int ix = ox * stride + kx - pad;
              if (iy < 0 || iy >= h || ix < 0 || ix >= w) continue;
              const double term = static_cast<double>(weights[((oc * in_c + ic) * kernel + ky) * kernel + kx]) *
                                  in[(static_cast<size_t>(ic) * h + iy) * w + ix];
              sum += term;
              mag += std::abs(term);
            }
          }
        }
        const size_t o = (static_cast<size_t>(oc) * out_h + oy) * out_w + ox;
        out[o] = sum;
        magnitude[o] = mag;
      }
    }
  }
}

inline double clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

inline void avgpool(int c, int h, int w, int k, const float* in, std::vector<double>& out) {
  const int out_h = h / k, out_w = w / k;
  out.assign(static_cast<size_t>(c) * out_h * out_w, 0.0);
  for (int ch = 0; ch < c; ++ch)
    for (int y = 0; y < out_h; ++y)
      for (int x = 0; x < out_w; ++x) {
        double sum = 0.0;
        for (int ky = 0; ky < k; ++ky)
          for (int kx = 0; kx < k; ++kx) sum += in[(static_cast<size_t>(ch) * h + y * k + ky) * w + x * k + kx];
        out[(static_cast<size_t>(ch) * out_h + y) * out_w + x] = sum / (k * k);
      }
}

// align_corners=False bilinear in exact arithmetic, source = ratio * (dst + 0.5) - 0.5 clamped to
// [0, in - 1]; ratio is in/out for an output size, 1/scale_factor for F.interpolate(scale_factor=).
inline void resize_bilinear_with_ratio(int c, int in_h, int in_w, const float* in, int out_h, int out_w,
                                       double ratio_y, double ratio_x, std::vector<double>& out) {
  auto source = [](int dst, int in_size, double ratio, int& i0, int& i1, double& l1) {
    const double src = std::max(ratio * (dst + 0.5) - 0.5, 0.0);
    i0 = std::min(static_cast<int>(std::floor(src)), in_size - 1);
    i1 = std::min(i0 + 1, in_size - 1);
    l1 = src - i0;
  };
  out.assign(static_cast<size_t>(c) * out_h * out_w, 0.0);
  for (int ch = 0; ch < c; ++ch)
    for (int y = 0; y < out_h; ++y)
      for (int x = 0; x < out_w; ++x) {
        int y0, y1, x0, x1;
        double ly, lx;
        source(y, in_h, ratio_y, y0, y1, ly);
        source(x, in_w, ratio_x, x0, x1, lx);
        auto at = [&](int yy, int xx) {
          return static_cast<double>(in[(static_cast<size_t>(ch) * in_h + yy) * in_w + xx]);
        };
        out[(static_cast<size_t>(ch) * out_h + y) * out_w + x] =
            (1 - ly) * ((1 - lx) * at(y0, x0) + lx * at(y0, x1)) + ly * ((1 - lx) * at(y1, x0) + lx * at(y1, x1));
      }
}

// The output-size form, with ATen's source rule (scale rounded to float).
inline void resize_bilinear(int c, int in_h, int in_w, const float* in, int out_h, int out_w,
                            std::vector<double>& out) {
  resize_bilinear_with_ratio(c, in_h, in_w, in, out_h, out_w, static_cast<float>(in_h) / static_cast<float>(out_h),
                             static_cast<float>(in_w) / static_cast<float>(out_w), out);
}

inline void instance_norm(int c, int pixels, const float* in, double eps, std::vector<double>& out) {
  out.assign(static_cast<size_t>(c) * pixels, 0.0);
  for (int ch = 0; ch < c; ++ch) {
    const float* x = in + static_cast<size_t>(ch) * pixels;
    double mean = 0.0;
    for (int p = 0; p < pixels; ++p) mean += x[p];
    mean /= pixels;
    double var = 0.0;
    for (int p = 0; p < pixels; ++p) var += (x[p] - mean) * (x[p] - mean);
    var /= pixels;
    for (int p = 0; p < pixels; ++p) out[static_cast<size_t>(ch) * pixels + p] = (x[p] - mean) / std::sqrt(var + eps);
  }
}

// Softmax over the 65 channels of each cell; probability ky*8+kx goes to heat pixel (8y+ky, 8x+kx).
inline void softmax_heatmap8(int h, int w, const float* logits, std::vector<double>& heat) {
  const size_t plane = static_cast<size_t>(h) * w;
  heat.assign(64 * plane, 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double max_logit = -INFINITY;
      auto logit = [&](int k) { return static_cast<double>(logits[k * plane + y * w + x]); };
      for (int k = 0; k < 65; ++k) max_logit = std::max(max_logit, logit(k));
      double sum = 0.0;
      for (int k = 0; k < 65; ++k) sum += std::exp(logit(k) - max_logit);
      for (int ky = 0; ky < 8; ++ky)
        for (int kx = 0; kx < 8; ++kx)
          heat[static_cast<size_t>(y * 8 + ky) * (w * 8) + x * 8 + kx] = std::exp(logit(ky * 8 + kx) - max_logit) / sum;
    }
}

inline void space_to_depth8(int h, int w, const float* in, std::vector<float>& out) {
  const int ch = h / 8, cw = w / 8;
  out.assign(static_cast<size_t>(64) * ch * cw, 0.0f);
  for (int ky = 0; ky < 8; ++ky)
    for (int kx = 0; kx < 8; ++kx)
      for (int y = 0; y < ch; ++y)
        for (int x = 0; x < cw; ++x)
          out[((ky * 8 + kx) * static_cast<size_t>(ch) + y) * cw + x] =
              in[static_cast<size_t>(y * 8 + ky) * w + x * 8 + kx];
}

inline void l2norm_channels(int c, int pixels, const float* in, std::vector<double>& out) {
  out.assign(static_cast<size_t>(c) * pixels, 0.0);
  for (int p = 0; p < pixels; ++p) {
    auto at = [&](int ch) { return static_cast<double>(in[static_cast<size_t>(ch) * pixels + p]); };
    double sq = 0.0;
    for (int ch = 0; ch < c; ++ch) sq += at(ch) * at(ch);
    const double norm = std::max(std::sqrt(sq), 1e-12);
    for (int ch = 0; ch < c; ++ch) out[static_cast<size_t>(ch) * pixels + p] = at(ch) / norm;
  }
}

}  // namespace xfeat::kernels::reference
