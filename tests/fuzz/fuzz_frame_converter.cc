// libFuzzer entry point for the raw/V4L2 frame path: pixel format, layout, luma extraction, fit
// and area resize (FrameConverter). The first 8 bytes choose the format, frame size, fit and
// output size; the rest is the frame as a raw source or a camera buffer would hand it over.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "platform/capture/frame_converter.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace xfeat::capture;
  if (size < 8) return 0;
  const PixelFormat formats[] = {PixelFormat::kGrey, PixelFormat::kYuyv, PixelFormat::kUyvy,
                                 PixelFormat::kNv12};
  const PixelFormat format = formats[data[0] % 4];
  const int width = (data[1] | data[2] << 8) % 300 - 2;  // a few non-positive sizes too
  const int height = (data[3] | data[4] << 8) % 300 - 2;
  const FitMode fit = data[5] % 2 ? FitMode::kCentreCrop : FitMode::kResize;
  const int dst_w = data[6] % 96 + 1, dst_h = data[7] % 96 + 1;
  FrameLayout layout;
  if (!packed_frame_layout(format, width, height, &layout)) return 0;
  if (data[0] & 0x80) layout.stride_bytes += data[0] & 0x0F;  // padded rows, as cameras deliver
  FrameConverter converter;
  if (!converter.configure(layout, dst_w, dst_h, fit)) return 0;
  std::vector<uint8_t> dst(static_cast<size_t>(dst_w) * dst_h);
  (void)converter.convert(data + 8, size - 8, dst.data(), dst_w);
  return 0;
}
