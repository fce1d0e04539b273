// Whole-file reads for the weight readers: a weight file is small enough to hold in memory,
// and parsing from memory keeps the readers free of I/O and easy to fuzz.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace xfeat::codegen {

// Weight files beyond this are not XFeat (its checkpoint is ~6 MB, its ONNX exports 2-4 MB);
// refusing early keeps a wrong path from exhausting memory.
inline constexpr uint64_t kMaxWeightFileBytes = uint64_t{64} << 20;

// Reads `path` fully; throws CodegenError naming the path when it cannot be opened or read.
std::vector<uint8_t> read_file_bytes(const std::string& path);

}  // namespace xfeat::codegen
