// How a captured frame of one size becomes a frame of the graph's size (fixed at build time).
#pragma once

#include "xfeat/status.h"

namespace xfeat::capture {

enum class FitMode {
  // Area-resize the whole frame to the graph size; the aspect ratio changes if the two differ.
  // What `xfeat extract` does to image files, so the same picture gives the same frame.
  kResize,
  // Cut the largest centred region with the graph's aspect ratio, then area-resize it: no
  // stretching, the borders of the wider (or taller) side are lost.
  kCentreCrop,
};

// "resize" or "crop".
const char* fit_mode_name(FitMode mode);
Status parse_fit_mode(const char* name, FitMode* out);

struct CropRect {
  int x = 0, y = 0, width = 0, height = 0;
};

// The region of a src_w x src_h frame that fills a dst_w x dst_h frame. All sizes positive.
CropRect fit_region(int src_w, int src_h, int dst_w, int dst_h, FitMode mode);

// How graph-frame pixels map back to the picture the camera or file delivered, so results can be
// reported in source pixels (docs/stream-format.md):
//   source_x = x0 + x * to_source_x,  source_y = y0 + y * to_source_y
// The factors follow cli::ImageFrame's convention (source pixels per frame pixel).
struct SourceGeometry {
  int source_width = 0, source_height = 0;  // as delivered (before crop and resize)
  float x0 = 0.0f, y0 = 0.0f;               // top-left of the used region, source pixels
  float to_source_x = 1.0f, to_source_y = 1.0f;
};

SourceGeometry fit_geometry(int src_w, int src_h, const CropRect& region, int dst_w, int dst_h);

}  // namespace xfeat::capture
