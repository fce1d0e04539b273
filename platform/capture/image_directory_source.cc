#include "platform/capture/image_directory_source.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <strings.h>

#include <utility>

#include "platform/capture/monotonic_clock.h"
#include "platform/capture/source_error.h"
#include "platform/io/image_file.h"
#include "platform/io/regular_file.h"

namespace xfeat::capture {
namespace {

bool has_image_extension(const char* name) {
  static constexpr const char* kExtensions[] = {".png", ".pgm", ".ppm", ".jpg", ".jpeg"};
  const size_t n = std::strlen(name);
  for (const char* ext : kExtensions) {
    const size_t e = std::strlen(ext);
    if (n > e && strcasecmp(name + n - e, ext) == 0) return true;
  }
  return false;
}

}  // namespace

bool timestamp_from_file_name(const std::string& file_name, int64_t* t_us) {
  const size_t ext = file_name.rfind('.');
  const std::string stem = file_name.substr(0, ext);
  const size_t dot = stem.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == stem.size()) return false;
  int64_t seconds = 0;
  for (size_t i = 0; i < dot; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(stem[i])) || i >= 12) return false;  // 12 digits: no overflow
    seconds = seconds * 10 + (stem[i] - '0');
  }
  int64_t micros = 0;
  int digits = 0;
  for (size_t i = dot + 1; i < stem.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(stem[i]))) return false;
    if (digits < 6) {  // finer than a microsecond is dropped
      micros = micros * 10 + (stem[i] - '0');
      ++digits;
    }
  }
  for (; digits < 6; ++digits) micros *= 10;
  *t_us = seconds * 1000000 + micros;
  return true;
}

ImageDirectorySource::ImageDirectorySource(std::string directory, int frame_w, int frame_h, FitMode fit,
                                           const io::ImageLimits& limits)
    : directory_(std::move(directory)),
      name_("images:" + directory_),
      frame_w_(frame_w),
      frame_h_(frame_h),
      fit_(fit),
      limits_(limits),
      description_(name_) {}

Status ImageDirectorySource::start() {
  stop();
  if (frame_w_ <= 0 || frame_h_ <= 0) return source_error(name_.c_str(), "frame size %dx%d is not positive", frame_w_, frame_h_);
  DIR* dir = ::opendir(directory_.c_str());
  if (!dir) {
    return source_error(name_.c_str(), "cannot open directory %s: %s", directory_.c_str(), std::strerror(errno));
  }
  std::vector<std::string> names;
  while (const dirent* entry = ::readdir(dir)) {
    if (entry->d_name[0] != '.' && has_image_extension(entry->d_name)) names.emplace_back(entry->d_name);
  }
  ::closedir(dir);
  std::sort(names.begin(), names.end());
  const std::string prefix = directory_.empty() || directory_.back() == '/' ? directory_ : directory_ + "/";
  for (const std::string& n : names) {
    // stat, not lstat: a symlink to a regular file is fine, one to /dev/zero or a FIFO is not.
    const std::string path = prefix + n;
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) {
      std::fprintf(stderr, "%s: skipping %s: %s\n", name_.c_str(), path.c_str(), std::strerror(errno));
    } else if (!S_ISREG(st.st_mode)) {
      std::fprintf(stderr, "%s: skipping %s: it is %s, not a regular file\n", name_.c_str(), path.c_str(),
                   io::file_kind_name(st.st_mode));
    } else {
      files_.push_back(path);
    }
  }
  if (files_.empty()) {
    return source_error(name_.c_str(), "no image files (png, pgm, ppm, jpg, jpeg) in %s", directory_.c_str());
  }

  frame_.width = frame_w_;
  frame_.height = frame_h_;
  frame_.pixels.assign(static_cast<size_t>(frame_w_) * frame_h_, 0);
  next_index_ = 0;
  started_ = true;
  char text[64];
  std::snprintf(text, sizeof text, " (%zu files) -> %dx%d %s", files_.size(), frame_w_, frame_h_, fit_mode_name(fit_));
  description_ = name_ + text;
  return Status::ok();
}

Status ImageDirectorySource::next(CapturedFrame* out, int /*timeout_ms: files never wait*/) {
  if (!started_) return source_error(name_.c_str(), "next() before a successful start()");
  if (next_index_ >= files_.size()) {
    *out = CapturedFrame{};
    out->end_of_stream = true;
    return Status::ok();
  }
  const size_t index = next_index_;
  const std::string& path = files_[index];
  const int64_t read_time_us = monotonic_us();
  Status s = io::read_gray_image(path, &decoded_, limits_);
  if (!s) return source_error(name_.c_str(), "frame %zu: %s", index, s.message());
  // Files may differ in size; the conversion tables are rebuilt only when they do.
  const FrameLayout& in = converter_.input();
  if (!converter_.configured() || in.width != decoded_.width || in.height != decoded_.height) {
    FrameLayout layout;
    s = packed_frame_layout(PixelFormat::kGrey, decoded_.width, decoded_.height, &layout);
    if (s) s = converter_.configure(layout, frame_w_, frame_h_, fit_);
    if (!s) return source_error(name_.c_str(), "%s: %s", path.c_str(), s.message());
  }
  s = converter_.convert(decoded_.pixels.data(), decoded_.pixels.size(), frame_.pixels.data(), frame_w_);
  if (!s) return source_error(name_.c_str(), "%s: %s", path.c_str(), s.message());
  ++next_index_;

  const size_t slash = path.rfind('/');
  int64_t t_us = 0;
  out->image = image::view_of(frame_);
  out->t_capture_us = timestamp_from_file_name(path.substr(slash == std::string::npos ? 0 : slash + 1), &t_us)
                          ? t_us
                          : read_time_us;
  out->sequence = index;
  out->source = converter_.geometry();
  out->end_of_stream = false;
  return Status::ok();
}

void ImageDirectorySource::stop() {
  started_ = false;
  files_.clear();
  next_index_ = 0;
  description_ = name_;
}

}  // namespace xfeat::capture
