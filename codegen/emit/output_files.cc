#include "codegen/emit/output_files.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "codegen/codegen_error.h"

namespace xfeat::codegen {

OutputFiles::~OutputFiles() {
  for (const auto& t : temporaries_) std::remove(t.c_str());
}

void OutputFiles::add(const std::string& name, std::string contents) {
  files_.emplace_back(name, std::move(contents));
}

void OutputFiles::commit() {
  const std::string suffix = ".tmp" + std::to_string(::getpid());
  for (const auto& [name, contents] : files_) {
    const std::string tmp = dir_ + "/" + name + suffix;
    temporaries_.push_back(tmp);
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw CodegenError("cannot write " + tmp + ": " + std::strerror(errno));
    const bool ok = std::fwrite(contents.data(), 1, contents.size(), f) == contents.size();
    if (std::fclose(f) != 0 || !ok) throw CodegenError("cannot write " + tmp + ": " + std::strerror(errno));
  }
  for (size_t i = 0; i < files_.size(); ++i) {
    const std::string target = dir_ + "/" + files_[i].first;
    if (std::rename(temporaries_[i].c_str(), target.c_str()) != 0)
      throw CodegenError("cannot rename " + temporaries_[i] + " to " + target + ": " + std::strerror(errno));
  }
  temporaries_.clear();
}

}  // namespace xfeat::codegen
