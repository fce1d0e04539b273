// The xfeat_edge Python module: extraction, matching and tracking on numpy arrays, and the
// frame sources of the `xfeat` program, for prototyping on the board.
//
//   import xfeat_edge
//   f = xfeat_edge.Extractor().extract(gray)     # gray: uint8 HxW
//   f.keypoints (Nx2 float32, gray's pixels), f.scores (N), f.descriptors (Nx64)
//   xfeat_edge.match(f0, f1)                     # Mx2 int32 indices, mutual nearest neighbours
//   t = xfeat_edge.Tracker(); t.update(f)        # dict of ids, xy, prev_xy, age, inlier
//
// Images of another size than the graph's are area-resized to it and the keypoints scaled back,
// as `xfeat extract` does.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/image/resize_area.h"
#include "xfeat/extractor.h"
#include "xfeat/mnn_matcher.h"
#include "xfeat/open_frame_source.h"
#include "xfeat/tracker.h"
#include "xfeat_model.h"

namespace py = pybind11;

namespace xfeat::python {
namespace {

void check(const Status& s) {
  if (!s) throw std::runtime_error(s.message());
}

// One frame's features: kept in the runtime's own storage (for matching and tracking) with the
// factors mapping the graph frame back to the caller's image.
struct PyFeatures {
  explicit PyFeatures(int capacity) : features(capacity) {}
  Features features;
  float to_source_x = 1.0f, to_source_y = 1.0f;

  py::array_t<float> keypoints() const {
    py::array_t<float> a({features.count, 2});
    float* p = a.mutable_data();
    for (int i = 0; i < features.count; ++i) {
      p[2 * i] = features.xy[2 * i] * to_source_x;
      p[2 * i + 1] = features.xy[2 * i + 1] * to_source_y;
    }
    return a;
  }
  py::array_t<float> scores() const {
    py::array_t<float> a(features.count);
    std::memcpy(a.mutable_data(), features.scores.data(), sizeof(float) * features.count);
    return a;
  }
  py::array_t<float> descriptors() const {
    py::array_t<float> a({features.count, kDescriptorDim});
    std::memcpy(a.mutable_data(), features.descriptors.data(), sizeof(float) * features.count * kDescriptorDim);
    return a;
  }
};

class PyExtractor {
 public:
  PyExtractor(int top_k, float threshold, int threads)
      : extractor_(model::default_graph(), options(top_k, threshold, threads)) {
    check(extractor_.initialization_status());
  }

  PyFeatures extract(py::array_t<uint8_t, py::array::c_style | py::array::forcecast> gray) {
    if (gray.ndim() != 2) throw std::invalid_argument("extract: gray must be a uint8 HxW array");
    const int h = static_cast<int>(gray.shape(0)), w = static_cast<int>(gray.shape(1));
    const int fw = extractor_.frame_width(), fh = extractor_.frame_height();
    PyFeatures out(extractor_.options().capacity);
    image::GrayView frame{gray.data(), w, h, w};
    if (w != fw || h != fh) {
      resized_.resize(static_cast<size_t>(fw) * fh);
      check(image::resize_area_u8(frame, resized_.data(), fw, fh, fw));
      frame = image::GrayView{resized_.data(), fw, fh, fw};
      out.to_source_x = static_cast<float>(w) / fw;
      out.to_source_y = static_cast<float>(h) / fh;
    }
    {
      py::gil_scoped_release unlocked;
      check(extractor_.extract(frame, out.features));
    }
    return out;
  }

  int frame_width() const { return extractor_.frame_width(); }
  int frame_height() const { return extractor_.frame_height(); }

 private:
  static ExtractorOptions options(int top_k, float threshold, int threads) {
    ExtractorOptions o;
    o.top_k = top_k;
    o.capacity = top_k;
    o.detection_threshold = threshold;
    o.threads = threads;
    return o;
  }

  Extractor extractor_;
  std::vector<uint8_t> resized_;
};

py::array_t<int32_t> match(const PyFeatures& f0, const PyFeatures& f1, float min_cossim) {
  const int capacity = std::max(1, std::max(f0.features.count, f1.features.count));
  MnnMatcher matcher(capacity);
  Matches matches(capacity);
  check(matcher.match(f0.features.descriptors.data(), f0.features.count, f1.features.descriptors.data(),
                      f1.features.count, &matches, min_cossim));
  py::array_t<int32_t> a({matches.count, 2});
  int32_t* p = a.mutable_data();
  for (int i = 0; i < matches.count; ++i) {
    p[2 * i] = matches.pairs[i].i0;
    p[2 * i + 1] = matches.pairs[i].i1;
  }
  return a;
}

class PyTracker {
 public:
  PyTracker(const std::string& mode, float min_cossim, const std::string& verification, int capacity)
      : tracker_(options(mode, min_cossim, verification, capacity)), frame_(capacity) {}

  py::dict update(const PyFeatures& f) {
    check(tracker_.update(f.features, &frame_));
    const int n = frame_.count;
    py::array_t<int64_t> ids(n);
    py::array_t<float> xy({n, 2}), prev_xy({n, 2});
    py::array_t<int32_t> age(n);
    py::array_t<bool> inlier(n);
    for (int i = 0; i < n; ++i) {
      const TrackedPoint& p = frame_.points[i];
      ids.mutable_data()[i] = p.track_id;
      xy.mutable_data()[2 * i] = p.x * f.to_source_x;
      xy.mutable_data()[2 * i + 1] = p.y * f.to_source_y;
      prev_xy.mutable_data()[2 * i] = p.prev_x * f.to_source_x;
      prev_xy.mutable_data()[2 * i + 1] = p.prev_y * f.to_source_y;
      age.mutable_data()[i] = p.age;
      inlier.mutable_data()[i] = p.inlier;
    }
    py::dict d;
    d["frame"] = frame_.frame;
    d["ids"] = ids;
    d["xy"] = xy;
    d["prev_xy"] = prev_xy;
    d["age"] = age;
    d["inlier"] = inlier;
    d["homography"] = py::none();
    if (frame_.has_homography) {
      py::array_t<double> h({3, 3});
      std::memcpy(h.mutable_data(), frame_.homography, sizeof frame_.homography);
      d["homography"] = h;
    }
    return d;
  }

 private:
  static TrackerOptions options(const std::string& mode, float min_cossim, const std::string& verification,
                                int capacity) {
    TrackerOptions o = mode == "reference" ? TrackerOptions::realtime_demo() : TrackerOptions();
    if (mode != "reference" && mode != "previous")
      throw std::invalid_argument("Tracker: mode must be 'previous' or 'reference'");
    o.capacity = capacity;
    if (mode == "previous") o.min_cossim = min_cossim;
    if (verification == "homography")
      o.verification = GeometryModel::kHomography;
    else if (verification == "fundamental")
      o.verification = GeometryModel::kFundamental8Point;
    else if (verification != "none")
      throw std::invalid_argument("Tracker: verification must be 'none', 'homography' or 'fundamental'");
    return o;
  }

  Tracker tracker_;
  TrackFrame frame_;
};

// A --source URI of the `xfeat` program (images:DIR, raw:..., v4l2:/dev/video0, libcamera:...),
// iterated until its end as (grey frame of the graph's size, capture time in microseconds,
// (x0, y0, to_source_x, to_source_y): source pixel = x0 + frame pixel * to_source_x).
class PySource {
 public:
  PySource(const std::string& uri, int width, int height) {
    check(capture::open_frame_source(uri, width, height, &source_));
    check(source_->start());
  }
  ~PySource() { source_->stop(); }

  py::object next(int timeout_ms) {
    capture::CapturedFrame frame;
    {
      py::gil_scoped_release unlocked;
      check(source_->next(&frame, timeout_ms));
    }
    if (frame.end_of_stream) throw py::stop_iteration();
    const image::GrayView& v = frame.image;
    py::array_t<uint8_t> gray({v.height, v.width});
    for (int y = 0; y < v.height; ++y)
      std::memcpy(gray.mutable_data() + static_cast<size_t>(y) * v.width, v.row(y), v.width);
    const capture::SourceGeometry& g = frame.source;
    return py::make_tuple(gray, frame.t_capture_us, py::make_tuple(g.x0, g.y0, g.to_source_x, g.to_source_y));
  }
  std::string describe() const { return source_->describe(); }

 private:
  std::unique_ptr<capture::FrameSource> source_;
};

}  // namespace
}  // namespace xfeat::python

PYBIND11_MODULE(xfeat_edge, m) {
  using namespace xfeat::python;
  m.doc() = "XFeat feature extraction, matching and tracking (xfeat-edge)";
  py::class_<PyFeatures>(m, "Features")
      .def_property_readonly("keypoints", &PyFeatures::keypoints, "Nx2 float32 (x, y) in the image's pixels")
      .def_property_readonly("scores", &PyFeatures::scores, "N float32, best first")
      .def_property_readonly("descriptors", &PyFeatures::descriptors, "Nx64 float32, unit length")
      .def("__len__", [](const PyFeatures& f) { return f.features.count; })
      .def("__getitem__", [](const PyFeatures& f, const std::string& key) -> py::object {
        if (key == "keypoints") return f.keypoints();
        if (key == "scores") return f.scores();
        if (key == "descriptors") return f.descriptors();
        throw py::key_error(key);
      });
  py::class_<PyExtractor>(m, "Extractor")
      .def(py::init<int, float, int>(), py::arg("top_k") = xfeat::kDefaultTopK, py::arg("threshold") = 0.05f,
           py::arg("threads") = 0)
      .def("extract", &PyExtractor::extract, py::arg("gray"), "Features of a uint8 HxW grey image")
      .def_property_readonly("frame_width", &PyExtractor::frame_width)
      .def_property_readonly("frame_height", &PyExtractor::frame_height);
  m.def("match", &match, py::arg("f0"), py::arg("f1"), py::arg("min_cossim") = xfeat::MnnMatcher::kNoMinCossim,
        "Mutual nearest neighbours: Mx2 int32 (index in f0, index in f1)");
  py::class_<PyTracker>(m, "Tracker")
      .def(py::init<const std::string&, float, const std::string&, int>(), py::arg("mode") = "previous",
           py::arg("min_cossim") = xfeat::MnnMatcher::kNoMinCossim, py::arg("verification") = "none",
           py::arg("capacity") = xfeat::kDefaultTopK)
      .def("update", &PyTracker::update, py::arg("features"));
  py::class_<PySource>(m, "FrameSource")
      .def(py::init<const std::string&, int, int>(), py::arg("uri"), py::arg("width"), py::arg("height"))
      .def("next", &PySource::next, py::arg("timeout_ms") = 2000)
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", [](PySource& s) { return s.next(2000); })
      .def("describe", &PySource::describe);
}
