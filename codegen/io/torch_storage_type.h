// The torch storage classes a checkpoint may name (torch.FloatStorage, ...): element size, and
// how one little-endian element becomes a float. The restricted unpickler allows exactly these
// storage globals, so this table is also part of its allow-list.
#pragma once

#include <cstdint>
#include <string>

namespace xfeat::codegen {

struct TorchStorageType {
  const char* global;  // "torch FloatStorage": module and name as the pickle spells them
  int element_bytes;
  bool is_float;                         // false: stored as integers/bools (num_batches_tracked)
  float (*to_float)(const uint8_t* le);  // one little-endian element
};

// nullptr when `global` is not a known storage class.
const TorchStorageType* find_torch_storage_type(const std::string& global);

}  // namespace xfeat::codegen
