#include "codegen/io/file_bytes.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "codegen/codegen_error.h"

namespace xfeat::codegen {

std::vector<uint8_t> read_file_bytes(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) {
    throw CodegenError("cannot open weights " + path + ": " + std::strerror(errno));
  }
  std::vector<uint8_t> bytes;
  uint8_t chunk[1 << 16];
  size_t got = 0;
  while ((got = std::fread(chunk, 1, sizeof chunk, file.get())) > 0) {
    if (bytes.size() + got > kMaxWeightFileBytes) {
      throw CodegenError("weights file " + path + " is larger than " +
                         std::to_string(kMaxWeightFileBytes) + " bytes");
    }
    bytes.insert(bytes.end(), chunk, chunk + got);
  }
  if (std::ferror(file.get())) {
    throw CodegenError("cannot read weights " + path + " (is it a directory?)");
  }
  return bytes;
}

}  // namespace xfeat::codegen
