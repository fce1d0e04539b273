#include "cli/image_frame.h"

#include "platform/io/image_file.h"
#include "runtime/image/resize_area.h"

namespace xfeat::cli {

const char kMaxImagePixelsHelp[] =
    "  --max-image-pixels N   refuse image files of more than N pixels, from their header, before\n"
    "                   decoding (default and maximum 67108864 = 64 Mpixel; 65535 per side)\n";

Status get_image_limits(const CommandLine& cl, io::ImageLimits* out) {
  int max_pixels = 0;
  Status s = cl.get_int("--max-image-pixels", static_cast<int>(io::kMaxImagePixels), 1,
                        static_cast<int>(io::kMaxImagePixels), &max_pixels);
  if (s) out->max_pixels = max_pixels;
  return s;
}

Status load_image_frame(const std::string& path, int frame_w, int frame_h, ImageFrame* out,
                        const io::ImageLimits& limits) {
  image::GrayImage source;
  Status s = io::read_gray_image(path, &source, limits);
  if (!s) return s;
  out->source_w = source.width;
  out->source_h = source.height;
  if (source.width == frame_w && source.height == frame_h) {
    out->frame = std::move(source);
    out->to_source_x = out->to_source_y = 1.0f;
    return Status::ok();
  }
  out->frame.width = frame_w;
  out->frame.height = frame_h;
  out->frame.pixels.assign(static_cast<size_t>(frame_w) * frame_h, 0);
  out->to_source_x = static_cast<float>(source.width) / frame_w;
  out->to_source_y = static_cast<float>(source.height) / frame_h;
  return image::resize_area_u8(image::view_of(source), out->frame.pixels.data(), frame_w, frame_h, frame_w);
}

}  // namespace xfeat::cli
