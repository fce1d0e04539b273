// MJPEG over HTTP: one multipart/x-mixed-replace response whose parts are JPEGs. Browsers show
// each part as it completes, replacing the last, in an <img> element.
#pragma once

#include <cstddef>
#include <cstdint>

namespace xfeat::view {

constexpr char kMjpegContentType[] = "multipart/x-mixed-replace; boundary=xfeatframe";
constexpr size_t kMjpegPartOverheadBytes = 128;  // boundary and part headers around a JPEG

// One part (boundary, part headers, the JPEG, CRLF) into out[0, cap); returns its length, 0 if it
// does not fit.
size_t format_mjpeg_part(const uint8_t* jpeg, size_t jpeg_size, uint8_t* out, size_t cap);

}  // namespace xfeat::view
