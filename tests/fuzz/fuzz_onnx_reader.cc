// libFuzzer entry point for read_onnx (protobuf parse + XFeat layer mapping). A CodegenError is
// the reader rejecting bad input, as it should; any other exception, a sanitizer report or a
// timeout is a bug.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "codegen/codegen_error.h"
#include "codegen/io/onnx_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    xfeat::codegen::read_onnx(std::vector<uint8_t>(data, data + size), "fuzz-input.onnx");
  } catch (const xfeat::codegen::CodegenError&) {
  }
  return 0;
}
