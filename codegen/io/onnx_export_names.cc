#include "codegen/io/onnx_export_names.h"

#include <cctype>

namespace xfeat::codegen {
namespace {

// torch.onnx's module-path names spell "block1.0" as "block1_0".
std::string dotted_indices(const std::string& name) {
  std::string out = name;
  for (size_t i = 0; i + 1 < out.size(); ++i) {
    if (out[i] == '_' && std::isdigit(static_cast<unsigned char>(out[i + 1]))) out[i] = '.';
  }
  return out;
}

bool ends_at_boundary(const std::string& name, const std::string& tail) {
  if (name.size() < tail.size()) return false;
  const size_t start = name.size() - tail.size();
  return name.compare(start, tail.size(), tail) == 0 && (start == 0 || name[start - 1] == '.');
}

}  // namespace

std::string layer_named_by(const std::string& tensor_name, const std::vector<std::string>& layers,
                           const std::vector<std::string>& suffixes) {
  const std::string name = dotted_indices(tensor_name);
  for (const std::string& layer : layers) {
    for (const std::string& suffix : suffixes) {
      if (ends_at_boundary(name, layer + suffix)) return layer;
    }
  }
  return "";
}

}  // namespace xfeat::codegen
