// Errors of the offline generator. Codegen is a host tool, so it reports with exceptions;
// every message names the file, tensor, opcode or global at fault.
#pragma once

#include <stdexcept>
#include <string>

namespace xfeat::codegen {

class CodegenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace xfeat::codegen
