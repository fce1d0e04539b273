// A weight file as the generator sees it: named fp32 tensors, independent of the file format.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace xfeat::codegen {

struct Tensor {
  std::vector<int64_t> shape;
  std::vector<float> data;  // row-major; integer tensors (num_batches_tracked) are converted
  bool is_float = true;     // false for tensors stored as integers in the file
};

// Ordered by name so that everything derived from it is deterministic.
using TensorMap = std::map<std::string, Tensor>;

inline int64_t element_count(const std::vector<int64_t>& shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::string shape_string(const std::vector<int64_t>& shape);  // "[64,24,3,3]"

}  // namespace xfeat::codegen
