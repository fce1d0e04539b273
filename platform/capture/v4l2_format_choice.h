// Which of a camera's formats and sizes to capture at. Formats: the first of GREY, YUYV, UYVY,
// NV12 the camera offers (cheapest luma first: GREY is luma already, packed 4:2:2 is the common
// webcam raw format). Sizes: the smallest that still covers the graph's frame, so the picture is
// only ever shrunk.
#pragma once

#include <vector>

#include "platform/capture/pixel_format.h"
#include "platform/capture/v4l2_query.h"

namespace xfeat::capture {

// Index into `formats` of the preferred convertible format, or -1 when there is none.
int choose_capture_format(const std::vector<V4l2Format>& formats, PixelFormat* chosen);

// The size to ask for when the URI names none. Among discrete sizes that cover frame_w x frame_h:
// the same aspect ratio first, then the smallest area; if none covers: the largest. Ranges
// (stepwise/continuous) and unenumerated sizes: the frame size itself (the driver rounds it).
void choose_capture_size(const std::vector<V4l2FrameSize>& sizes, int frame_w, int frame_h, int* width,
                         int* height);

}  // namespace xfeat::capture
