#!/usr/bin/env python3
"""embed_minimal.py SOURCE_URI: what main.cc does, with the xfeat_edge Python module.

SOURCE_URI as for `xfeat track --source` (images:DIR, v4l2:/dev/video0, ...). Prints each frame's
tracks (id x y, in the source's pixels) on stdout, then the frames per second on stderr."""
import sys
import time

import xfeat_edge

if len(sys.argv) != 2:
    sys.exit("usage: embed_minimal.py SOURCE_URI   (images:DIR, v4l2:/dev/video0, ...)")
extractor = xfeat_edge.Extractor()
tracker = xfeat_edge.Tracker()
source = xfeat_edge.FrameSource(sys.argv[1], extractor.frame_width, extractor.frame_height)
start, frames = time.monotonic(), 0
for gray, t_capture_us, (x0, y0, sx, sy) in source:
    tracks = tracker.update(extractor.extract(gray))
    for track_id, (x, y) in zip(tracks["ids"], tracks["xy"]):
        print(f"{tracks['frame']} {track_id} {x0 + x * sx:.2f} {y0 + y * sy:.2f}")
    frames += 1
print(f"embed_minimal.py: {frames} frames, {frames / (time.monotonic() - start):.1f} frames per second",
      file=sys.stderr)
