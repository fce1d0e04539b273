// Tracks come out of the graph in its frame's pixels; streams report them in the source's.
#pragma once

#include "platform/capture/frame_fit.h"
#include "runtime/track/track_frame.h"

namespace xfeat {

// Maps every point (and the homography, if any) of `f` from frame pixels to source pixels.
void to_source_pixels(const capture::SourceGeometry& g, TrackFrame* f);

}  // namespace xfeat
