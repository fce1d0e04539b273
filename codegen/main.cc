// xfeat-codegen: published XFeat weights in, fixed C++ graph out (build-time host tool).
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "codegen/codegen_error.h"
#include "codegen/emit/cpp_emitter.h"
#include "codegen/emit/dense_graph_emitter.h"
#include "codegen/emit/fine_matcher_emitter.h"
#include "codegen/emit/kernel_selection.h"
#include "codegen/emit/output_files.h"
#include "codegen/emit/plan_report.h"
#include "codegen/emit/weight_packer.h"
#include "codegen/graph/graph.h"
#include "codegen/graph/xfeat_dense_graph.h"
#include "codegen/load_weights.h"
#include "codegen/model/folded_model.h"
#include "codegen/planner/plan_graph.h"

namespace {

constexpr char kUsage[] =
    "usage: xfeat-codegen --weights FILE [--weights FILE ...] [--frame-size WxH ...]\n"
    "                     [--isa generic|neon|avx512] --out DIR [--quiet]\n"
    "\n"
    "Reads XFeat weights (the official checkpoint xfeat.pt, or ONNX exports with BatchNorm folded or\n"
    "not), validates every tensor against the architecture, folds BatchNorm and writes into DIR:\n"
    "  xfeat_model.h             declarations of the generated graphs\n"
    "  xfeat_weights.cc          all weights, packed for the kernels, once per binary\n"
    "  xfeat_graph_WxH.cc        one fixed graph per frame size (kernel calls, arena offsets)\n"
    "  plan.json                 plan report of the first frame size (plan_WxH.json for the others)\n"
    "  xfeat_dense_graph_WxH_sS.cc  XFeat* dense graphs, scales 0.6 and 1.3 (plan_dense_WxH_sS.json)\n"
    "  xfeat_fine_matcher.cc     XFeat*'s match-refinement MLP (weights in xfeat_weights.cc)\n"
    "Default frame size 480x360; the network runs at the size rounded down to multiples of 32.\n"
    "--isa picks the kernels and their weight layouts (codegen/emit/kernel_selection.h): generic\n"
    "(default, portable), neon (aarch64 AdvSIMD kernels where they exist, generic elsewhere) or\n"
    "avx512 (x86-64 AVX-512F kernels where they exist; the graph refuses CPUs without it).\n"
    "On any error nothing is written and the exit status is 1.\n";

bool parse_size(const char* s, int* w, int* h) {
  char x = 0;
  char rest = 0;
  return std::sscanf(s, "%d%c%d%c", w, &x, h, &rest) == 3 && (x == 'x' || x == 'X') && *w > 0 && *h > 0 &&
         *w <= 8192 && *h <= 8192;
}

int run(int argc, char** argv) {
  using namespace xfeat::codegen;
  std::vector<std::string> weights;
  std::vector<std::pair<int, int>> sizes;
  std::string out_dir;
  bool quiet = false;
  Isa isa = Isa::kGeneric;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) throw CodegenError(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "--weights") {
      weights.push_back(value());
    } else if (arg == "--frame-size") {
      int w, h;
      const char* v = value();
      if (!parse_size(v, &w, &h)) throw CodegenError(std::string("bad --frame-size '") + v + "', expected WxH");
      sizes.emplace_back(w, h);
    } else if (arg == "--out") {
      out_dir = value();
    } else if (arg == "--isa") {
      isa = parse_isa(value());
    } else if (arg == "--quiet") {
      quiet = true;
    } else {
      throw CodegenError("unknown argument '" + arg + "' (see --help)");
    }
  }
  if (weights.empty()) throw CodegenError("no --weights given (see --help)");
  if (out_dir.empty()) throw CodegenError("no --out DIR given (see --help)");
  if (sizes.empty()) sizes.emplace_back(480, 360);
  struct stat st;
  if (::stat(out_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw CodegenError("output directory " + out_dir + " does not exist");

  const LoadedWeights loaded = load_weight_files(weights);
  const FoldedModel model = fold_model(loaded.tensors, loaded.source);
  PackedWeights packed = pack_backbone(model, isa);
  pack_fine_matcher(model, &packed);

  std::vector<PlannedGraph> graphs;
  for (const auto& [w, h] : sizes) {
    PlannedGraph p;
    p.graph = build_xfeat_graph(w, h);
    add_kernel_scratch(&p.graph, isa);
    p.arena_bytes = plan_graph_arena(&p.graph, kArenaAlignment);
    graphs.push_back(std::move(p));
  }

  // XFeat*: per frame size, one dense graph per scale of detect_and_compute_dense.
  std::vector<PlannedGraph> dense_graphs;
  for (const auto& [w, h] : sizes)
    for (double scale : kStarScales) {
      PlannedGraph p;
      p.graph = build_xfeat_dense_graph(w, h, scale);
      add_kernel_scratch(&p.graph, isa);
      p.arena_bytes = plan_graph_arena(&p.graph, kArenaAlignment);
      dense_graphs.push_back(std::move(p));
    }

  OutputFiles files(out_dir);
  files.add("xfeat_model.h", emit_model_header(graphs, loaded.source, emit_star_declarations(dense_graphs)));
  files.add("xfeat_weights.cc", emit_weights_cc(packed, loaded.source));
  for (size_t i = 0; i < graphs.size(); ++i) {
    const std::string sym = graph_symbol(graphs[i].graph);
    files.add("xfeat_graph_" + sym + ".cc", emit_graph_cc(graphs[i], packed, loaded.source));
    files.add(i == 0 ? "plan.json" : "plan_" + sym + ".json",
              plan_report_json(graphs[i], packed.bytes(), loaded.source));
  }
  for (const PlannedGraph& p : dense_graphs) {
    const std::string sym = dense_graph_symbol(p.graph);
    files.add("xfeat_dense_graph_" + sym + ".cc", emit_dense_graph_cc(p, packed, loaded.source));
    files.add("plan_dense_" + sym + ".json", plan_report_json(p, packed.bytes(), loaded.source));
  }
  files.add("xfeat_fine_matcher.cc", emit_fine_matcher_cc(model, packed, loaded.source));
  files.commit();
  if (!quiet)
    for (const auto* group : {&graphs, &dense_graphs})
      for (const auto& g : *group) std::printf("xfeat-codegen: %s\n", plan_summary_line(g, packed.bytes()).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const xfeat::codegen::CodegenError& e) {
    std::fprintf(stderr, "xfeat-codegen: error: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "xfeat-codegen: internal error: %s\n", e.what());
  }
  return 1;
}
