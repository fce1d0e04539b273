#include "codegen/load_weights.h"

#include <cstdio>
#include <cstring>

#include "codegen/codegen_error.h"
#include "codegen/io/checkpoint_reader.h"
#include "codegen/io/file_bytes.h"
#include "codegen/io/onnx_reader.h"

namespace xfeat::codegen {
namespace {

// Identifies the weights in generated files; not a security hash.
std::string fnv1a64(const std::vector<uint8_t>& bytes) {
  uint64_t h = 1469598103934665603ull;
  for (uint8_t b : bytes) h = (h ^ b) * 1099511628211ull;
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(h));
  return s;
}

std::string base_name(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

LoadedWeights load_weight_files(const std::vector<std::string>& paths) {
  if (paths.empty()) throw CodegenError("no weights given (--weights FILE)");
  LoadedWeights loaded;
  for (const std::string& path : paths) {
    const std::vector<uint8_t> bytes = read_file_bytes(path);
    if (bytes.empty()) throw CodegenError("weights file " + path + " is empty");
    // A zip archive (torch.save) starts with a local file header; anything else is tried as ONNX.
    const bool is_zip = bytes.size() >= 4 && std::memcmp(bytes.data(), "PK\x03\x04", 4) == 0;
    TensorMap tensors;
    if (is_zip) {
      tensors = read_checkpoint(bytes, path);
    } else {
      try {
        tensors = read_onnx(bytes, path);
      } catch (const CodegenError& e) {
        throw CodegenError(std::string(e.what()) + "; it is not a PyTorch checkpoint (zip) either");
      }
    }
    for (auto& [name, tensor] : tensors)
      if (!loaded.tensors.emplace(name, std::move(tensor)).second)
        throw CodegenError(path + ": tensor " + name + " is also in an earlier weights file");
    if (!loaded.source.empty()) loaded.source += ", ";
    loaded.source += base_name(path) + " fnv1a64:" + fnv1a64(bytes);
  }
  return loaded;
}

}  // namespace xfeat::codegen
