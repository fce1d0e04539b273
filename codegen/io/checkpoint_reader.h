// torch.save checkpoints (the zip format of torch >= 1.6) into a TensorMap, without Python.
//
// The zip holds one top folder of any name (xfeat/, archive/, ...) with data.pkl, the pickled
// state dict, and data/<key>, one raw little-endian storage per key. Each tensor is
// _rebuild_tensor_v2(storage, offset, sizes, strides, ...): general strides are honoured and
// every index is checked against its storage. Values become float; integer and bool tensors
// (BatchNorm num_batches_tracked) keep is_float = false. Keys are kept as written, e.g.
// "block5.1.layer.0.weight".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codegen/model/tensor_map.h"

namespace xfeat::codegen {

// `label` names the file in errors.
TensorMap read_checkpoint(const std::vector<uint8_t>& bytes, const std::string& label);
TensorMap read_checkpoint_file(const std::string& path);

}  // namespace xfeat::codegen
