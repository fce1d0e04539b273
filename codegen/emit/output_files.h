// The generator's outputs appear together or not at all: every file is written under a temporary
// name first, and only when all of them are complete are they renamed into place.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace xfeat::codegen {

class OutputFiles {
 public:
  explicit OutputFiles(std::string dir) : dir_(std::move(dir)) {}
  ~OutputFiles();  // removes temporaries of an uncommitted set

  void add(const std::string& name, std::string contents);
  // Writes all temporaries, then renames them; throws CodegenError, leaving no new file behind.
  void commit();

 private:
  std::string dir_;
  std::vector<std::pair<std::string, std::string>> files_;
  std::vector<std::string> temporaries_;
};

}  // namespace xfeat::codegen
