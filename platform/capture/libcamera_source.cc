// libcamera_source.h with libcamera (built when CMake finds libcamera; see CMakeLists.txt).
#include "platform/capture/libcamera_source.h"

#include <cstdlib>

#include <sys/mman.h>

#include <libcamera/libcamera.h>

#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "platform/capture/frame_converter.h"
#include "platform/capture/libcamera_manager.h"
#include "platform/capture/source_error.h"

namespace xfeat::capture {
namespace {

// libcamera logs INFO and WARN lines to stderr by default, which would interleave with our own
// output; keep its errors only, unless the user chose a level (LIBCAMERA_LOG_LEVELS).
void quiet_libcamera_logs() { ::setenv("LIBCAMERA_LOG_LEVELS", "*:ERROR", /*overwrite=*/0); }


// libcamera formats whose first plane is luma, in order of preference, and how to read them.
struct LumaFormat {
  libcamera::PixelFormat libcamera_format;
  PixelFormat luma_layout;  // NV12's rule (a Y plane) also fits YUV420 and NV21
};
const LumaFormat kLumaFormats[] = {
    {libcamera::formats::YUV420, PixelFormat::kNv12}, {libcamera::formats::NV12, PixelFormat::kNv12},
    {libcamera::formats::NV21, PixelFormat::kNv12},   {libcamera::formats::YUYV, PixelFormat::kYuyv},
    {libcamera::formats::UYVY, PixelFormat::kUyvy},   {libcamera::formats::R8, PixelFormat::kGrey},
};

const LumaFormat* find_luma_format(const libcamera::PixelFormat& f) {
  for (const LumaFormat& l : kLumaFormats) {
    if (l.libcamera_format == f) return &l;
  }
  return nullptr;
}

class LibcameraSource final : public FrameSource {
 public:
  LibcameraSource(int index, int frame_w, int frame_h, FitMode fit, int buffer_count)
      : index_(index), frame_w_(frame_w), frame_h_(frame_h), fit_(fit), buffer_count_(buffer_count) {
    std::snprintf(name_, sizeof name_, "libcamera:%d", index);
    description_ = name_;
  }
  ~LibcameraSource() override { stop(); }

  Status start() override {
    stop();
    Status s = start_camera();
    if (!s) stop();  // unwind: camera stop, buffers, release, manager
    return s;
  }

  Status next(CapturedFrame* out, int timeout_ms) override {
    return next_into(out, frame_.pixels.data(), frame_w_, timeout_ms);
  }

  // Converts the camera's buffer straight into dst (a CaptureThread slot), then requeues it.
  Status next_into(CapturedFrame* out, uint8_t* dst, int stride_bytes, int timeout_ms) override {
    if (!running_) return source_error(name_, "next() before a successful start()");
    libcamera::Request* request = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      auto has_news = [this] { return completed_count_ > 0 || disconnected_; };
      if (timeout_ms < 0) {
        ready_.wait(lock, has_news);
      } else if (!ready_.wait_for(lock, std::chrono::milliseconds(timeout_ms), has_news)) {
        return source_error(name_, "no frame within %d ms (timed out)", timeout_ms);
      }
      if (disconnected_) return source_error(name_, "camera disconnected");
      request = completed_[completed_head_];
      completed_head_ = (completed_head_ + 1) % completed_.size();
      --completed_count_;
    }
    libcamera::FrameBuffer* buffer = request->findBuffer(stream_);
    const Mapping& map = mappings_[request->cookie()];
    const libcamera::FrameMetadata& meta = buffer->metadata();
    Status s = Status::ok();
    if (meta.status != libcamera::FrameMetadata::FrameSuccess) {
      s = source_error(name_, "frame %u failed in the camera pipeline", meta.sequence);
    } else {
      s = converter_.convert(map.luma, map.luma_bytes, dst, stride_bytes);
      if (!s) s = source_error(name_, "%s", s.message());
    }
    out->image = image::GrayView{dst, frame_w_, frame_h_, stride_bytes};
    out->t_capture_us = static_cast<int64_t>(meta.timestamp / 1000);  // ns, CLOCK_BOOTTIME/MONOTONIC
    out->sequence = meta.sequence;
    out->source = converter_.geometry();
    out->end_of_stream = false;
    // Recycle the request with its buffer, as the cam app does.
    request->reuse(libcamera::Request::ReuseBuffers);
    if (camera_->queueRequest(request) < 0 && s) s = source_error(name_, "cannot requeue a capture request");
    return s;
  }

  void stop() override {
    if (running_) camera_->stop();  // completes outstanding requests as cancelled
    running_ = false;
    if (camera_) {
      camera_->requestCompleted.disconnect(this);
      camera_->disconnected.disconnect(this);
    }
    for (Mapping& m : mappings_) {
      if (m.base) ::munmap(m.base, m.length);
    }
    mappings_.clear();
    requests_.clear();
    if (allocator_ && stream_) allocator_->free(stream_);
    allocator_.reset();
    stream_ = nullptr;
    if (acquired_) camera_->release();
    acquired_ = false;
    config_.reset();
    camera_.reset();
    manager_.reset();  // the last user stops it
    {
      std::lock_guard<std::mutex> lock(mutex_);
      completed_count_ = 0;
      completed_head_ = 0;
      disconnected_ = false;
    }
    description_ = name_;
  }

  const char* describe() const override { return description_.c_str(); }
  int frame_width() const override { return frame_w_; }
  int frame_height() const override { return frame_h_; }

 private:
  struct Mapping {
    void* base = nullptr;
    size_t length = 0;
    const uint8_t* luma = nullptr;
    size_t luma_bytes = 0;
  };

  Status start_camera() {
    quiet_libcamera_logs();
    manager_ = shared_camera_manager();
    if (!manager_) return source_error(name_, "libcamera camera manager failed to start");
    std::vector<std::shared_ptr<libcamera::Camera>> cameras = manager_->cameras();
    if (index_ < 0 || static_cast<size_t>(index_) >= cameras.size()) {
      if (cameras.empty()) return source_error(name_, "no libcamera cameras found");
      return source_error(name_, "no camera %d: libcamera found %zu (libcamera:0..%zu)", index_, cameras.size(),
                          cameras.size() - 1);
    }
    camera_ = cameras[static_cast<size_t>(index_)];
    if (camera_->acquire() != 0) return source_error(name_, "camera %s is in use by another program", camera_->id().c_str());
    acquired_ = true;

    // A named vector, not a braced list: newer libcamera takes a Span here.
    const libcamera::StreamRoles roles{libcamera::StreamRole::Viewfinder};
    config_ = camera_->generateConfiguration(roles);
    if (!config_ || config_->empty()) return source_error(name_, "camera offers no viewfinder stream");
    libcamera::StreamConfiguration& cfg = config_->at(0);
    const LumaFormat* chosen = nullptr;
    std::string offered;
    const std::vector<libcamera::PixelFormat> formats = cfg.formats().pixelformats();
    for (const LumaFormat& l : kLumaFormats) {
      for (const libcamera::PixelFormat& f : formats) {
        if (!chosen && f == l.libcamera_format) chosen = &l;
      }
    }
    for (const libcamera::PixelFormat& f : formats) offered += (offered.empty() ? "" : ", ") + f.toString();
    if (!chosen) {
      return source_error(name_, "no format convertible to grey; the camera offers %s",
                          offered.empty() ? "none" : offered.c_str());
    }
    cfg.pixelFormat = chosen->libcamera_format;
    cfg.size = libcamera::Size(static_cast<unsigned>(frame_w_), static_cast<unsigned>(frame_h_));
    cfg.bufferCount = static_cast<unsigned>(buffer_count_ < 3 ? 3 : buffer_count_);
    if (config_->validate() == libcamera::CameraConfiguration::Invalid) {
      return source_error(name_, "camera rejected %s %dx%d", cfg.pixelFormat.toString().c_str(), frame_w_, frame_h_);
    }
    // validate() may adjust size and format (to the nearest supported): re-check the format.
    chosen = find_luma_format(cfg.pixelFormat);
    if (!chosen) return source_error(name_, "camera switched to %s, which is not grey-convertible", cfg.pixelFormat.toString().c_str());
    if (camera_->configure(config_.get()) != 0) return source_error(name_, "camera configuration failed");
    stream_ = cfg.stream();

    FrameLayout layout;
    Status s = packed_frame_layout(chosen->luma_layout, static_cast<int>(cfg.size.width),
                                   static_cast<int>(cfg.size.height), &layout);
    if (!s) return source_error(name_, "%s", s.message());
    if (static_cast<int>(cfg.stride) > layout.stride_bytes) layout.stride_bytes = static_cast<int>(cfg.stride);
    s = converter_.configure(layout, frame_w_, frame_h_, fit_);
    if (!s) return source_error(name_, "%s", s.message());

    allocator_ = std::make_unique<libcamera::FrameBufferAllocator>(camera_);
    if (allocator_->allocate(stream_) < 0) return source_error(name_, "cannot allocate capture buffers");
    const std::vector<std::unique_ptr<libcamera::FrameBuffer>>& buffers = allocator_->buffers(stream_);
    for (size_t i = 0; i < buffers.size(); ++i) {
      const libcamera::FrameBuffer::Plane& plane = buffers[i]->planes()[0];
      // mmap offsets must be page-aligned: map the dmabuf from its start up to the end of plane 0.
      Mapping m;
      m.length = plane.offset + plane.length;
      m.base = ::mmap(nullptr, m.length, PROT_READ, MAP_SHARED, plane.fd.get(), 0);
      if (m.base == MAP_FAILED) return source_error(name_, "cannot map buffer %zu: %s", i, std::strerror(errno));
      m.luma = static_cast<const uint8_t*>(m.base) + plane.offset;
      m.luma_bytes = plane.length;
      mappings_.push_back(m);
      std::unique_ptr<libcamera::Request> request = camera_->createRequest(i);
      if (!request || request->addBuffer(stream_, buffers[i].get()) != 0) {
        return source_error(name_, "cannot create capture request %zu", i);
      }
      requests_.push_back(std::move(request));
    }
    frame_.width = frame_w_;
    frame_.height = frame_h_;
    frame_.pixels.assign(static_cast<size_t>(frame_w_) * frame_h_, 0);
    completed_.assign(requests_.size(), nullptr);  // every request can be complete at once

    camera_->requestCompleted.connect(this, &LibcameraSource::on_request_completed);
    camera_->disconnected.connect(this, &LibcameraSource::on_disconnected);
    if (camera_->start() != 0) return source_error(name_, "camera failed to start");
    running_ = true;
    for (std::unique_ptr<libcamera::Request>& r : requests_) {
      if (camera_->queueRequest(r.get()) < 0) return source_error(name_, "cannot queue capture requests");
    }
    char text[256];
    std::snprintf(text, sizeof text, "%s (%s) %ux%u %s, %zu buffers -> %dx%d %s", name_, camera_->id().c_str(),
                  cfg.size.width, cfg.size.height, cfg.pixelFormat.toString().c_str(), requests_.size(), frame_w_,
                  frame_h_, fit_mode_name(fit_));
    description_ = text;
    return Status::ok();
  }

  // libcamera's thread: defer to next(), never process here.
  void on_request_completed(libcamera::Request* request) {
    if (request->status() == libcamera::Request::RequestCancelled) return;  // stop() in progress
    {
      std::lock_guard<std::mutex> lock(mutex_);
      completed_[(completed_head_ + completed_count_) % completed_.size()] = request;
      ++completed_count_;
    }
    ready_.notify_one();
  }

  void on_disconnected() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      disconnected_ = true;
    }
    ready_.notify_one();
  }

  const int index_, frame_w_, frame_h_;
  const FitMode fit_;
  const int buffer_count_;
  char name_[32];
  std::string description_;

  std::shared_ptr<libcamera::CameraManager> manager_;  // shared by the process (libcamera_manager.h)
  std::shared_ptr<libcamera::Camera> camera_;
  bool acquired_ = false;
  bool running_ = false;
  std::unique_ptr<libcamera::CameraConfiguration> config_;
  libcamera::Stream* stream_ = nullptr;
  std::unique_ptr<libcamera::FrameBufferAllocator> allocator_;
  std::vector<Mapping> mappings_;                          // by request cookie = buffer index
  std::vector<std::unique_ptr<libcamera::Request>> requests_;
  FrameConverter converter_;
  image::GrayImage frame_;

  std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<libcamera::Request*> completed_;  // ring, capacity = number of requests
  size_t completed_head_ = 0, completed_count_ = 0;
  bool disconnected_ = false;
};

}  // namespace

bool libcamera_support_built() { return true; }

Status open_libcamera_source(int index, int frame_w, int frame_h, FitMode fit, int buffer_count,
                             std::unique_ptr<FrameSource>* out) {
  if (frame_w <= 0 || frame_h <= 0) return Status::error("libcamera:%d: frame size %dx%d is not positive", index, frame_w, frame_h);
  *out = std::make_unique<LibcameraSource>(index, frame_w, frame_h, fit, buffer_count);
  return Status::ok();
}

std::string list_libcamera_cameras() {
  quiet_libcamera_logs();
  const std::shared_ptr<libcamera::CameraManager> manager = shared_camera_manager();
  if (!manager) return "libcamera: camera manager failed to start\n";
  std::string text;
  {  // every Camera reference must be gone before the manager stops
    const std::vector<std::shared_ptr<libcamera::Camera>> cameras = manager->cameras();
    for (size_t i = 0; i < cameras.size(); ++i) {
      const std::optional<std::string> model = cameras[i]->properties().get(libcamera::properties::Model);
      text += "libcamera:" + std::to_string(i) + "  " + cameras[i]->id();
      if (model) text += "  (" + *model + ")";
      text += "\n";
    }
  }
  if (text.empty()) text = "no libcamera cameras found\n";
  return text;
}

}  // namespace xfeat::capture
