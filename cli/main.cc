// xfeat: the command-line front end of xfeat-edge.
#include <cstdio>
#include <cstring>

#include "cli/commands.h"
#include "xfeat/features.h"
#include "xfeat_model.h"

namespace {

constexpr char kHelp[] =
    "usage: xfeat COMMAND [ARGS]   (xfeat COMMAND --help for details)\n"
    "\n"
    "  extract IMAGE   detect XFeat keypoints and descriptors in one image\n"
    "  match IMG1 IMG2 match two images (mutual nearest neighbours)\n"
    "  track           track matches over an image sequence or a camera, as a stream\n"
    "  devices         list cameras with their formats and sizes\n"
    "  bench           time extraction on this machine\n"
    "  version         print the build's graph, weights and capacity\n";

}  // namespace

namespace xfeat::cli {

int fail(const char* command, const Status& status) {
  std::fprintf(stderr, "xfeat %s: error: %s\n", command, status.message());
  return 1;
}

}  // namespace xfeat::cli

int main(int argc, char** argv) {
  using namespace xfeat::cli;
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    std::fputs(kHelp, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const char* command = argv[1];
  if (!std::strcmp(command, "extract")) return extract_command(argc - 2, argv + 2);
  if (!std::strcmp(command, "bench")) return bench_command(argc - 2, argv + 2);
  if (!std::strcmp(command, "match")) return match_command(argc - 2, argv + 2);
  if (!std::strcmp(command, "track")) return track_command(argc - 2, argv + 2);
  if (!std::strcmp(command, "devices")) return devices_command(argc - 2, argv + 2);
  if (!std::strcmp(command, "version") || !std::strcmp(command, "--version")) {
    const xfeat::GraphDesc& g = xfeat::model::default_graph();
    std::printf("xfeat-edge 0.1.0: graph %s (network %dx%d, %s kernels), arena %zu bytes, top-k capacity %d\n"
                "weights: %s\n",
                g.name, g.net_w, g.net_h, g.isa, g.arena_bytes, xfeat::kDefaultTopK, g.weights_source);
    return 0;
  }
  std::fprintf(stderr, "xfeat: unknown command '%s'\n\n%s", command, kHelp);
  return 2;
}
