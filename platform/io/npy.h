// NumPy .npy files (format version 1.0, little-endian, C order): the exchange format of the
// goldens and of `xfeat extract --out`. Only the dtypes the project uses: float32 and int32.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "xfeat/status.h"

namespace xfeat::io {

struct NpyArray {
  std::vector<int64_t> shape;
  std::vector<float> f32;    // filled for dtype <f4
  std::vector<int32_t> i32;  // filled for dtype <i4 (and <i8, narrowed with a range check)
  bool is_float = true;
  int64_t size() const;
};

Status read_npy(const std::string& path, NpyArray* out);

// Writes to a temporary name and renames, so a failed write leaves no partial file.
Status write_npy(const std::string& path, const float* data, const std::vector<int64_t>& shape);
Status write_npy(const std::string& path, const int32_t* data, const std::vector<int64_t>& shape);

}  // namespace xfeat::io
