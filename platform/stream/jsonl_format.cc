#include "platform/stream/jsonl_format.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace xfeat::stream {
namespace {

// Pixels and milliseconds get 3 decimals (1/1000 px, far below any matcher's error); larger
// magnitudes switch to the shortest exact form so a field never exceeds ~15 characters.
constexpr float kFixedLimit = 1e9f;
constexpr int kFixedDecimals = 3;

// Appends text while it fits; after the first overflow it only remembers that it failed.
class LineBuilder {
 public:
  LineBuilder(char* buf, size_t cap) : buf_(buf), end_(buf + cap), pos_(buf) {}

  bool overflowed() const { return overflowed_; }
  size_t length() const { return static_cast<size_t>(pos_ - buf_); }

  void text(const char* s) {
    const size_t n = std::strlen(s);
    if (!room(n)) return;
    std::memcpy(pos_, s, n);
    pos_ += n;
  }
  void character(char c) {
    if (!room(1)) return;
    *pos_++ = c;
  }
  template <typename Integer>
  void integer(Integer v) {
    if (overflowed_) return;
    const std::to_chars_result r = std::to_chars(pos_, end_, v);
    advance(r);
  }
  // JSON has no NaN or infinity: they are written as null.
  void pixel(float v) {
    if (overflowed_) return;
    if (!std::isfinite(v)) return text("null");
    const std::to_chars_result r =
        std::fabs(v) < kFixedLimit ? std::to_chars(pos_, end_, v, std::chars_format::fixed,
                                                   kFixedDecimals)
                                   : std::to_chars(pos_, end_, v);
    advance(r);
  }
  // Homography entries: shortest text that reads back as the same double.
  void exact(double v) {
    if (overflowed_) return;
    if (!std::isfinite(v)) return text("null");
    advance(std::to_chars(pos_, end_, v));
  }
  void terminate() {
    if (room(1)) *pos_ = '\0';  // not counted in length()
  }

 private:
  bool room(size_t n) {
    if (overflowed_ || static_cast<size_t>(end_ - pos_) < n) overflowed_ = true;
    return !overflowed_;
  }
  void advance(const std::to_chars_result& r) {
    if (r.ec != std::errc()) {
      overflowed_ = true;
      return;
    }
    pos_ = r.ptr;
  }

  char* buf_;
  char* end_;
  char* pos_;
  bool overflowed_ = false;
};

}  // namespace

Status format_jsonl(const TrackFrame& frame, const JsonlOptions& options, char* buf, size_t cap,
                    size_t* length) {
  *length = 0;
  if (frame.count < 0 || frame.count > frame.capacity()) {
    return Status::error("JSONL stream: frame %llu has an invalid count %d (capacity %d)",
                         static_cast<unsigned long long>(frame.frame), frame.count,
                         frame.capacity());
  }
  LineBuilder line(buf, cap);
  line.text("{\"frame\":");
  line.integer(frame.frame);
  line.text(",\"t_capture_us\":");
  line.integer(frame.t_capture_us);
  line.text(",\"latency_ms\":");
  line.pixel(frame.latency_ms);
  line.text(",\"count\":");
  line.integer(frame.count);
  line.text(",\"tracks\":[");
  for (int i = 0; i < frame.count && !line.overflowed(); ++i) {
    const TrackedPoint& p = frame.points[i];
    if (i != 0) line.character(',');
    line.character('[');
    line.integer(p.track_id);
    line.character(',');
    line.pixel(p.x);
    line.character(',');
    line.pixel(p.y);
    line.character(',');
    line.pixel(p.prev_x);
    line.character(',');
    line.pixel(p.prev_y);
    line.character(',');
    line.integer(p.age);
    line.text(p.inlier ? ",1]" : ",0]");
  }
  line.character(']');
  if (frame.has_confidence) {
    line.text(",\"confidence\":[");
    for (int i = 0; i < frame.count && !line.overflowed(); ++i) {
      if (i != 0) line.character(',');
      line.pixel(frame.points[i].confidence);  // 3 decimals, as pixels
    }
    line.character(']');
  }
  if (options.reference_mode || frame.has_homography) {
    line.text(",\"homography\":");
    if (!frame.has_homography) {
      line.text("null");
    } else {
      line.character('[');
      for (int i = 0; i < 9; ++i) {
        if (i != 0) line.character(',');
        line.exact(frame.homography[i]);
      }
      line.character(']');
    }
  }
  line.text("}\n");
  line.terminate();
  if (line.overflowed()) {
    return Status::error("JSONL stream: buffer of %zu bytes too small for frame %llu (%d tracks)",
                         cap, static_cast<unsigned long long>(frame.frame), frame.count);
  }
  *length = line.length();
  return Status::ok();
}

}  // namespace xfeat::stream
