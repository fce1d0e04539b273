#include "platform/stream/jsonl_parser.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace xfeat::stream {
namespace {

// Nesting allowed inside skipped (unknown) values; deeper input is refused, not recursed into.
constexpr int kMaxSkipDepth = 16;

class JsonCursor {
 public:
  JsonCursor(const char* text, size_t n) : begin_(text), p_(text), end_(text + n) {}

  size_t offset() const { return static_cast<size_t>(p_ - begin_); }
  bool at_end() {
    skip_space();
    return p_ == end_;
  }

  void skip_space() {
    while (p_ != end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r')) ++p_;
  }
  bool consume(char c) {
    skip_space();
    if (p_ == end_ || *p_ != c) return false;
    ++p_;
    return true;
  }
  bool peek(char c) {
    skip_space();
    return p_ != end_ && *p_ == c;
  }
  bool literal(const char* word) {
    skip_space();
    const size_t n = std::strlen(word);
    if (static_cast<size_t>(end_ - p_) < n || std::memcmp(p_, word, n) != 0) return false;
    p_ += n;
    return true;
  }

  // A string's raw bytes between the quotes (escapes are skipped over, not decoded: this
  // format's keys have none, so an escaped key simply matches nothing).
  bool string(const char** s, size_t* n) {
    if (!consume('"')) return false;
    const char* start = p_;
    while (p_ != end_ && *p_ != '"') {
      if (*p_ == '\\' && end_ - p_ >= 2) ++p_;
      ++p_;
    }
    if (p_ == end_) return false;
    *s = start;
    *n = static_cast<size_t>(p_ - start);
    ++p_;
    return true;
  }

  template <typename Integer>
  bool integer(Integer* v) {
    skip_space();
    const std::from_chars_result r = std::from_chars(p_, end_, *v);
    if (r.ec != std::errc() || r.ptr == p_) return false;
    // "12.5" or "1e3" is not an integer: refuse rather than silently truncate.
    if (r.ptr != end_ && (*r.ptr == '.' || *r.ptr == 'e' || *r.ptr == 'E')) return false;
    p_ = r.ptr;
    return true;
  }

  // A number, or null (NaN).
  template <typename Real>
  bool real(Real* v) {
    if (literal("null")) {
      *v = std::numeric_limits<Real>::quiet_NaN();
      return true;
    }
    skip_space();
    const std::from_chars_result r = std::from_chars(p_, end_, *v);
    if (r.ec != std::errc() || r.ptr == p_) return false;
    p_ = r.ptr;
    return true;
  }

  bool boolean_or_bit(bool* v) {
    if (literal("true") || literal("1")) return *v = true, true;
    if (literal("false") || literal("0")) return *v = false, true;
    return false;
  }

  // Skips any JSON value (for keys this reader does not know).
  bool skip_value(int depth = 0) {
    if (depth > kMaxSkipDepth) return false;
    skip_space();
    if (p_ == end_) return false;
    const char* s;
    size_t n;
    if (*p_ == '"') return string(&s, &n);
    if (*p_ == '{' || *p_ == '[') {
      const char close = *p_ == '{' ? '}' : ']';
      const bool object = *p_ == '{';
      ++p_;
      if (consume(close)) return true;
      do {
        if (object && !(string(&s, &n) && consume(':'))) return false;
        if (!skip_value(depth + 1)) return false;
      } while (consume(','));
      return consume(close);
    }
    if (literal("true") || literal("false") || literal("null")) return true;
    double number;
    return real(&number);
  }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
};

bool key_is(const char* key, size_t n, const char* name) {
  return std::strlen(name) == n && std::memcmp(key, name, n) == 0;
}

Status syntax_error(const JsonCursor& cursor, const char* what) {
  return Status::error("JSONL stream: %s at byte %zu", what, cursor.offset());
}

Status parse_tracks(JsonCursor& in, TrackFrame* out, int* count) {
  *count = 0;
  if (!in.consume('[')) return syntax_error(in, "\"tracks\" is not an array");
  if (in.consume(']')) return Status::ok();
  do {
    if (*count >= out->capacity()) {
      return Status::error("JSONL stream: more tracks than the output holds (%d)",
                           out->capacity());
    }
    TrackedPoint& p = out->points[*count];
    const bool ok = in.consume('[') && in.integer(&p.track_id) && in.consume(',') &&
                    in.real(&p.x) && in.consume(',') && in.real(&p.y) && in.consume(',') &&
                    in.real(&p.prev_x) && in.consume(',') && in.real(&p.prev_y) &&
                    in.consume(',') && in.integer(&p.age) && in.consume(',') &&
                    in.boolean_or_bit(&p.inlier) && in.consume(']');
    if (!ok) {
      return syntax_error(in, "a track is not [track_id, x, y, prev_x, prev_y, age, inlier]");
    }
    ++*count;
  } while (in.consume(','));
  if (!in.consume(']')) return syntax_error(in, "unterminated \"tracks\"");
  return Status::ok();
}

// The per-track confidences, in the tracks' order (the key may come before or after "tracks").
Status parse_confidence(JsonCursor& in, TrackFrame* out, int* count) {
  *count = 0;
  if (!in.consume('[')) return syntax_error(in, "\"confidence\" is not an array");
  if (in.consume(']')) return Status::ok();
  do {
    if (*count >= out->capacity()) {
      return Status::error("JSONL stream: more confidences than the output holds (%d)", out->capacity());
    }
    if (!in.real(&out->points[*count].confidence)) return syntax_error(in, "a confidence is not a number");
    ++*count;
  } while (in.consume(','));
  if (!in.consume(']')) return syntax_error(in, "unterminated \"confidence\"");
  return Status::ok();
}

Status parse_homography(JsonCursor& in, TrackFrame* out) {
  out->has_homography = false;
  for (double& h : out->homography) h = 0.0;
  if (in.literal("null")) return Status::ok();
  if (!in.consume('[')) return syntax_error(in, "\"homography\" is neither an array nor null");
  for (int i = 0; i < 9; ++i) {
    if ((i != 0 && !in.consume(',')) || !in.real(&out->homography[i])) {
      return syntax_error(in, "\"homography\" is not 9 numbers");
    }
  }
  if (!in.consume(']')) return syntax_error(in, "\"homography\" is not 9 numbers");
  out->has_homography = true;
  return Status::ok();
}

}  // namespace

Status parse_jsonl(const char* line, size_t n, TrackFrame* out) {
  JsonCursor in(line, n);
  bool have_frame = false, have_time = false, have_latency = false, have_tracks = false;
  bool have_count = false;
  long long declared_count = 0;
  int tracks = 0, confidences = 0;
  out->has_homography = false;
  out->has_confidence = false;
  for (double& h : out->homography) h = 0.0;

  if (!in.consume('{')) return syntax_error(in, "expected '{'");
  if (!in.consume('}')) {
    do {
      const char* key;
      size_t key_size;
      if (!in.string(&key, &key_size) || !in.consume(':')) {
        return syntax_error(in, "expected a key");
      }
      bool ok = true;
      if (key_is(key, key_size, "frame")) {
        ok = have_frame = in.integer(&out->frame);
      } else if (key_is(key, key_size, "t_capture_us")) {
        ok = have_time = in.integer(&out->t_capture_us);
      } else if (key_is(key, key_size, "latency_ms")) {
        ok = have_latency = in.real(&out->latency_ms);
      } else if (key_is(key, key_size, "count")) {
        ok = have_count = in.integer(&declared_count);
      } else if (key_is(key, key_size, "tracks")) {
        const Status s = parse_tracks(in, out, &tracks);
        if (!s) return s;
        have_tracks = true;
      } else if (key_is(key, key_size, "confidence")) {
        const Status s = parse_confidence(in, out, &confidences);
        if (!s) return s;
        out->has_confidence = true;
      } else if (key_is(key, key_size, "homography")) {
        const Status s = parse_homography(in, out);
        if (!s) return s;
      } else {
        ok = in.skip_value();
      }
      if (!ok) return syntax_error(in, "bad value");
    } while (in.consume(','));
    if (!in.consume('}')) return syntax_error(in, "expected ',' or '}'");
  }
  if (!in.at_end()) return syntax_error(in, "trailing characters after the object");
  if (!have_frame || !have_time || !have_latency || !have_tracks) {
    return Status::error("JSONL stream: missing key \"%s\"",
                         !have_frame ? "frame" : !have_time ? "t_capture_us"
                                               : !have_latency ? "latency_ms" : "tracks");
  }
  if (have_count && declared_count != tracks) {
    return Status::error("JSONL stream: frame %llu says count %lld but has %d tracks",
                         static_cast<unsigned long long>(out->frame), declared_count, tracks);
  }
  if (out->has_confidence && confidences != tracks) {
    return Status::error("JSONL stream: frame %llu has %d confidences for %d tracks",
                         static_cast<unsigned long long>(out->frame), confidences, tracks);
  }
  out->count = tracks;
  return Status::ok();
}

}  // namespace xfeat::stream
