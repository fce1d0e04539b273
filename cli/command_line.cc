#include "cli/command_line.h"

#include <cerrno>
#include <cstdlib>

namespace xfeat::cli {

Status CommandLine::parse(int argc, char** argv, const std::vector<OptionSpec>& specs) {
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.size() < 2 || arg[0] != '-' || arg == "-") {
      positionals_.push_back(arg);
      continue;
    }
    const OptionSpec* spec = nullptr;
    for (const auto& s : specs)
      if (arg == s.name) spec = &s;
    if (!spec) return Status::error("unknown option %s (see --help)", arg.c_str());
    if (!spec->takes_value) {
      values_[arg] = "";
    } else {
      if (i + 1 >= argc) return Status::error("option %s needs a value", arg.c_str());
      values_[arg] = argv[++i];
    }
  }
  return Status::ok();
}

std::string CommandLine::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

Status CommandLine::get_int(const std::string& name, int fallback, int lo, int hi, int* out) const {
  auto it = values_.find(name);
  if (it == values_.end()) {
    *out = fallback;
    return Status::ok();
  }
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(it->second.c_str(), &end, 10);
  if (errno || end == it->second.c_str() || *end || v < lo || v > hi)
    return Status::error("%s takes a whole number from %d to %d, got '%s'", name.c_str(), lo, hi, it->second.c_str());
  *out = static_cast<int>(v);
  return Status::ok();
}

Status CommandLine::get_float(const std::string& name, float fallback, float lo, float hi, float* out) const {
  auto it = values_.find(name);
  if (it == values_.end()) {
    *out = fallback;
    return Status::ok();
  }
  char* end = nullptr;
  errno = 0;
  const float v = std::strtof(it->second.c_str(), &end);
  if (errno || end == it->second.c_str() || *end || !(v >= lo && v <= hi))
    return Status::error("%s takes a number from %g to %g, got '%s'", name.c_str(), lo, hi, it->second.c_str());
  *out = v;
  return Status::ok();
}

}  // namespace xfeat::cli
