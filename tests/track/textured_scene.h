// Grey frames with exact sub-pixel ground truth for Lucas–Kanade tests: a smooth random texture
// (a canvas of noise, upsampled and blurred) seen through a homography per frame, with scene
// points on it reported as keypoints at their integer pixel (as XFeat's heatmap peaks are), each
// with its own unit descriptor. frame(x) = canvas(H^-1 x): H maps canvas to frame pixels.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "xfeat/features.h"
#include "xfeat/gray_image.h"

namespace xfeat::testing {

class TexturedScene {
 public:
  static constexpr int kCanvasW = 640, kCanvasH = 480;

  TexturedScene(unsigned seed, int points) : canvas_(static_cast<size_t>(kCanvasW) * kCanvasH), xy_(points) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> grey(0.0f, 255.0f);
    constexpr int kCoarse = 4;  // texture features about 4 canvas pixels across
    const int cw = kCanvasW / kCoarse + 2, ch = kCanvasH / kCoarse + 2;
    std::vector<float> coarse(static_cast<size_t>(cw) * ch);
    for (float& v : coarse) v = grey(rng);
    for (int y = 0; y < kCanvasH; ++y)
      for (int x = 0; x < kCanvasW; ++x) {
        const float u = x / float(kCoarse), v = y / float(kCoarse);
        const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
        const float a = u - u0, b = v - v0;
        auto c = [&](int i, int j) { return coarse[static_cast<size_t>(j) * cw + i]; };
        canvas_[static_cast<size_t>(y) * kCanvasW + x] = (1 - a) * (1 - b) * c(u0, v0) + a * (1 - b) * c(u0 + 1, v0) +
                                                         (1 - a) * b * c(u0, v0 + 1) + a * b * c(u0 + 1, v0 + 1);
      }
    std::uniform_real_distribution<double> px(20, kCanvasW - 20), py(20, kCanvasH - 20);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    descriptors_.resize(static_cast<size_t>(points) * kDescriptorDim);
    for (int p = 0; p < points; ++p) {
      xy_[p] = Eigen::Vector2d(px(rng), py(rng));
      float* d = descriptors_.data() + static_cast<size_t>(p) * kDescriptorDim;
      float norm = 0;
      for (int k = 0; k < kDescriptorDim; ++k) d[k] = normal(rng), norm += d[k] * d[k];
      for (int k = 0; k < kDescriptorDim; ++k) d[k] /= std::sqrt(norm);
    }
  }

  // The canvas bilinearly sampled at H^-1 of every pixel, times gain plus bias, clamped to 0..255.
  void render(const Eigen::Matrix3d& h, int w, int hgt, image::GrayImage* out, float gain = 1, float bias = 0) const {
    const Eigen::Matrix3d inv = h.inverse();
    out->width = w, out->height = hgt;
    out->pixels.assign(static_cast<size_t>(w) * hgt, 0);
    for (int y = 0; y < hgt; ++y)
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3d q = inv * Eigen::Vector3d(x, y, 1);
        const double u = std::clamp(q.x() / q.z(), 0.0, kCanvasW - 1.001), v = std::clamp(q.y() / q.z(), 0.0, kCanvasH - 1.001);
        const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
        const double a = u - u0, b = v - v0;
        auto c = [&](int i, int j) { return double(canvas_[static_cast<size_t>(j) * kCanvasW + i]); };
        const double g = (1 - a) * (1 - b) * c(u0, v0) + a * (1 - b) * c(u0 + 1, v0) + (1 - a) * b * c(u0, v0 + 1) +
                         a * b * c(u0 + 1, v0 + 1);
        out->pixels[static_cast<size_t>(y) * w + x] = static_cast<uint8_t>(std::clamp(std::lround(gain * g + bias), 0L, 255L));
      }
  }

  // Scene points inside the w x hgt frame under H, at their rounded pixel, best score first in
  // point order.
  void features(const Eigen::Matrix3d& h, int w, int hgt, Features* out) const {
    out->count = 0;
    for (int p = 0; p < static_cast<int>(xy_.size()) && out->count < out->capacity(); ++p) {
      const Eigen::Vector2d q = frame_position(h, p);
      if (!(q.x() >= 0 && q.y() >= 0 && q.x() <= w - 1 && q.y() <= hgt - 1)) continue;
      const int k = out->count++;
      out->xy[2 * k] = static_cast<float>(std::round(q.x()));
      out->xy[2 * k + 1] = static_cast<float>(std::round(q.y()));
      out->scores[k] = 1.0f - 1e-4f * k;
      std::copy_n(descriptors_.data() + static_cast<size_t>(p) * kDescriptorDim, kDescriptorDim,
                  out->descriptors.data() + static_cast<size_t>(k) * kDescriptorDim);
    }
  }

  Eigen::Vector2d frame_position(const Eigen::Matrix3d& h, int p) const {
    const Eigen::Vector3d q = h * Eigen::Vector3d(xy_[p].x(), xy_[p].y(), 1);
    return q.head<2>() / q.z();
  }

 private:
  std::vector<float> canvas_;
  std::vector<Eigen::Vector2d> xy_;
  std::vector<float> descriptors_;
};

// Canvas -> frame: the canvas shifted by (tx, ty) and rotated by `angle` about the frame centre.
inline Eigen::Matrix3d canvas_to_frame(double tx, double ty, double angle = 0) {
  Eigen::Matrix3d to_centre, rot, back;
  to_centre << 1, 0, -320 + tx, 0, 1, -240 + ty, 0, 0, 1;
  rot << std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0, 0, 0, 1;
  back << 1, 0, 240, 0, 1, 180, 0, 0, 1;
  return back * rot * to_centre;
}

}  // namespace xfeat::testing
