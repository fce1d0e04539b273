// `libcamera[:INDEX]`: a camera through libcamera (Raspberry Pi CSI cameras on current kernels,
// where the sensor is not a plain V4L2 capture node). Built only when CMake finds libcamera
// (XFEAT_LIBCAMERA=AUTO|ON|OFF); otherwise open_libcamera_source() says so.
//
// The stream is configured at the size nearest the graph's frame in the first grey-convertible
// format the camera offers (YUV420, NV12, YUYV, UYVY, R8), then converted like V4L2 frames.
// Requests are created once and recycled; libcamera's completion callback runs on libcamera's
// thread and only queues the request for next() (the cam app's pattern).
#pragma once

#include <memory>
#include <string>

#include "xfeat/frame_fit.h"
#include "xfeat/frame_source.h"
#include "xfeat/status.h"

namespace xfeat::capture {

// True when this build includes libcamera support.
bool libcamera_support_built();

// Makes an (unstarted) source for camera `index` in libcamera's camera list. Without libcamera
// support: "built without libcamera support" error.
Status open_libcamera_source(int index, int frame_w, int frame_h, FitMode fit, int buffer_count,
                             std::unique_ptr<FrameSource>* out);

// One line per camera libcamera sees ("libcamera:0  /base/soc/i2c0mux/i2c@1/imx219@10  (imx219)"),
// or why there are none; for `xfeat devices`. libcamera allows one camera manager per process:
// call it while no libcamera source is started.
std::string list_libcamera_cameras();

}  // namespace xfeat::capture
