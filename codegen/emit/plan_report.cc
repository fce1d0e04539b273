#include "codegen/emit/plan_report.h"

#include <cstdio>
#include <sstream>

namespace xfeat::codegen {
namespace {

std::string json_string(const std::string& v) {
  std::string s = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') s += '\\';
    s += c;
  }
  return s + "\"";
}

std::string shape(const Buffer& b) {
  return "[" + std::to_string(b.c) + ", " + std::to_string(b.h) + ", " + std::to_string(b.w) + "]";
}

int64_t total_macs(const Graph& g) {
  int64_t macs = 0;
  for (const Op& op : g.ops) macs += op.macs;
  return macs;
}

}  // namespace

std::string plan_report_json(const PlannedGraph& planned, size_t weight_bytes, const std::string& source) {
  const Graph& g = planned.graph;
  size_t sum_bytes = 0;
  for (const Buffer& b : g.buffers) sum_bytes += b.bytes();
  std::ostringstream s;
  s << "{\n"
    << "  \"generator\": \"xfeat-codegen\",\n"
    << "  \"weights_source\": " << json_string(source) << ",\n"
    << "  \"frame_size\": [" << g.frame_w << ", " << g.frame_h << "],\n"
    << "  \"network_size\": [" << g.net_w << ", " << g.net_h << "],\n";
  if (g.input_scale > 0.0)  // a dense (XFeat*) graph: the frame is resized by input_scale first
    s << "  \"input_scale\": " << g.input_scale << ",\n"
      << "  \"scaled_size\": [" << g.scaled_w << ", " << g.scaled_h << "],\n";
  s << "  \"arena_bytes\": " << planned.arena_bytes << ",\n"
    << "  \"peak_live_bytes\": " << peak_live_bytes(g) << ",\n"
    << "  \"sum_of_buffer_bytes\": " << sum_bytes << ",\n"
    << "  \"weight_bytes\": " << weight_bytes << ",\n"
    << "  \"total_macs\": " << total_macs(g) << ",\n"
    << "  \"layers\": [\n";
  for (size_t i = 0; i < g.ops.size(); ++i) {
    const Op& op = g.ops[i];
    const Buffer& out = g.buffers[op.output];
    s << "    {\"name\": " << json_string(op.layer.empty() ? out.name : op.layer) << ", \"op\": "
      << json_string(std::string(op_name(op.kind)) + (op.relu ? "+relu" : "")) << ", \"inputs\": [";
    for (size_t k = 0; k < op.inputs.size(); ++k) {
      if (k) s << ", ";
      const int in = op.inputs[k];
      if (in == kFrameInput)
        s << "[1, " << g.frame_h << ", " << g.frame_w << "]";
      else
        s << shape(g.buffers[in]);
    }
    s << "], \"output\": " << shape(out) << ", \"macs\": " << op.macs << ", \"offset\": " << out.offset
      << ", \"bytes\": " << out.bytes() << ", \"live\": [" << out.first_op << ", " << out.last_op << "]";
    if (op.scratch >= 0)  // the kernel's arena scratch (KernelConfig::scratch_floats), live during this op
      s << ", \"scratch\": {\"offset\": " << g.buffers[op.scratch].offset << ", \"bytes\": " << g.buffers[op.scratch].bytes()
        << ", \"slots\": " << g.buffers[op.scratch].c << "}";
    s << "}"
      << (i + 1 < g.ops.size() ? "," : "") << "\n";
  }
  s << "  ]\n}\n";
  return s.str();
}

std::string plan_summary_line(const PlannedGraph& planned, size_t weight_bytes) {
  const Graph& g = planned.graph;
  char scale[64] = "";
  if (g.input_scale > 0.0)
    std::snprintf(scale, sizeof scale, " dense x%g, scaled %dx%d", g.input_scale, g.scaled_w, g.scaled_h);
  char line[320];
  std::snprintf(line, sizeof line,
                "xfeat %dx%d%s (network %dx%d): %zu ops, %.3f GMAC, arena %zu bytes (peak live %zu), weights %zu bytes",
                g.frame_w, g.frame_h, scale, g.net_w, g.net_h, g.ops.size(), total_macs(g) / 1e9, planned.arena_bytes,
                peak_live_bytes(g), weight_bytes);
  return line;
}

}  // namespace xfeat::codegen
