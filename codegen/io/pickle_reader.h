// A restricted unpickler for torch.save state dicts. It is a small pickle VM that never imports
// or executes anything: it builds a PickleValue tree, allows only the globals a state dict needs
// (collections.OrderedDict, torch._utils._rebuild_tensor_v2, torch.*Storage) and only the
// opcodes torch emits with pickle protocols 2-4. Anything else throws CodegenError naming the
// global or the opcode and its offset, e.g.
//   forbidden global 'os system' in xfeat.pt:xfeat/data.pkl
//   unsupported pickle opcode 'i' (INST) at offset 1234 in xfeat.pt:xfeat/data.pkl
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "codegen/io/pickle_value.h"

namespace xfeat::codegen {

// Limits that keep hostile streams from exhausting memory; a state dict needs far less.
inline constexpr size_t kMaxPickleStackDepth = size_t{1} << 20;
inline constexpr size_t kMaxPickleMemoEntries = size_t{1} << 20;

// `label` names the stream in errors (e.g. "xfeat.pt:xfeat/data.pkl").
PickleDocument read_pickle(const uint8_t* data, size_t size, const std::string& label);

// True for the globals read_pickle lets through ("collections OrderedDict", ...).
bool is_allowed_pickle_global(const std::string& global);

}  // namespace xfeat::codegen
