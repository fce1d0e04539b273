// embed_minimal SOURCE_URI: XFeat tracks of a camera or an image directory in a program of your
// own. SOURCE_URI as for `xfeat track --source`: images:DIR, v4l2:/dev/video0, libcamera:0, ...
// Prints the tracks (the match stream, JSON Lines: docs/stream-format.md) on stdout, then the
// frames per second on stderr.
#include <cstdio>

#include "xfeat/pipeline.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: embed_minimal SOURCE_URI   (images:DIR, v4l2:/dev/video0, ...)\n");
    return 2;
  }
  xfeat::TrackSessionOptions options;  // the defaults of `xfeat track`
  options.source = argv[1];
  options.sink = "-";  // stdout; "tcp://0.0.0.0:9000" would serve the tracks instead

  xfeat::TrackSession session;
  xfeat::Status s = session.open(options);  // reserves all memory, reads the first frame
  while (s && !session.done()) s = session.step();  // one frame: extract, track, send
  const xfeat::Status closed = session.close();
  if (!s || !closed) {
    std::fprintf(stderr, "embed_minimal: %s\n", s ? closed.message() : s.message());
    return 1;
  }
  const xfeat::TrackSummary& summary = session.summary();
  std::fprintf(stderr, "embed_minimal: %llu frames, %.1f frames per second, %.0f tracks per frame\n",
               static_cast<unsigned long long>(summary.frames), summary.fps(), summary.tracks_per_frame());
  return 0;
}
