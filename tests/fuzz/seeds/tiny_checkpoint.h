// A five-tensor torch.save checkpoint written by hand: float, double, half and long storages,
// a transposed view sharing a storage, a storage offset, a 0-d tensor. Small enough to be a
// fuzz seed, with the TensorMap read_checkpoint must return for it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codegen/model/tensor_map.h"

namespace xfeat::fuzz {

struct TinyCheckpoint {
  std::vector<uint8_t> zip;
  codegen::TensorMap expected;
};

// `folder` is the zip's top folder (torch uses the file's stem; XFeat's is "xfeat").
TinyCheckpoint tiny_checkpoint(const std::string& folder = "tiny");

}  // namespace xfeat::fuzz
