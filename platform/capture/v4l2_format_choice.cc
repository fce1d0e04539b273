#include "platform/capture/v4l2_format_choice.h"

#include <cstdint>

namespace xfeat::capture {

int choose_capture_format(const std::vector<V4l2Format>& formats, PixelFormat* chosen) {
  static constexpr PixelFormat kPreference[] = {PixelFormat::kGrey, PixelFormat::kYuyv, PixelFormat::kUyvy,
                                                PixelFormat::kNv12};
  for (PixelFormat wanted : kPreference) {
    for (size_t i = 0; i < formats.size(); ++i) {
      if (formats[i].fourcc == pixel_format_fourcc(wanted)) {
        *chosen = wanted;
        return static_cast<int>(i);
      }
    }
  }
  return -1;
}

void choose_capture_size(const std::vector<V4l2FrameSize>& sizes, int frame_w, int frame_h, int* width,
                         int* height) {
  *width = frame_w;
  *height = frame_h;
  const V4l2FrameSize* best = nullptr;
  // Ordering key, smaller is better: (does not cover, aspect differs, area), except that for
  // sizes that do not cover, a larger area is better.
  auto key_less = [&](const V4l2FrameSize& a, const V4l2FrameSize& b) {
    auto covers = [&](const V4l2FrameSize& s) { return s.max_w >= frame_w && s.max_h >= frame_h; };
    auto same_aspect = [&](const V4l2FrameSize& s) {
      return static_cast<int64_t>(s.max_w) * frame_h == static_cast<int64_t>(s.max_h) * frame_w;
    };
    const int64_t area_a = static_cast<int64_t>(a.max_w) * a.max_h;
    const int64_t area_b = static_cast<int64_t>(b.max_w) * b.max_h;
    if (covers(a) != covers(b)) return covers(a);
    if (!covers(a)) return area_a > area_b;
    if (same_aspect(a) != same_aspect(b)) return same_aspect(a);
    return area_a < area_b;
  };
  for (const V4l2FrameSize& s : sizes) {
    if (!s.discrete()) return;  // a range: the driver picks the nearest to the frame size
    if (!best || key_less(s, *best)) best = &s;
  }
  if (best) {
    *width = best->max_w;
    *height = best->max_h;
  }
}

}  // namespace xfeat::capture
