// libFuzzer entry point for the URI parsers: --source (frame_source_uri.h), --out
// (sink_uri.h) and pixel format names.
#include <cstddef>
#include <cstdint>
#include <string>

#include "platform/capture/frame_source_uri.h"
#include "platform/stream/sink_uri.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  xfeat::capture::FrameSourceUri source;
  if (xfeat::capture::parse_frame_source_uri(text, &source) &&
      source.kind == xfeat::capture::SourceKind::kRaw) {
    xfeat::capture::FrameLayout layout;  // a parsed raw size must be one the layout accepts or refuses cleanly
    (void)xfeat::capture::packed_frame_layout(source.format, source.width, source.height, &layout);
  }
  xfeat::stream::SinkUri sink;
  (void)xfeat::stream::parse_sink_uri(text, &sink);
  xfeat::capture::PixelFormat format;
  (void)xfeat::capture::parse_pixel_format(text.c_str(), &format);
  return 0;
}
