// libFuzzer entry point for the restricted unpickler alone. Inside a checkpoint, mutations of
// data.pkl mostly die at the zip CRC check; fuzzing the stream directly reaches the VM.
// A CodegenError is the reader rejecting bad input; anything else is a bug.
#include <cstddef>
#include <cstdint>

#include "codegen/codegen_error.h"
#include "codegen/io/pickle_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    xfeat::codegen::read_pickle(data, size, "fuzz-input.pkl");
  } catch (const xfeat::codegen::CodegenError&) {
  }
  return 0;
}
