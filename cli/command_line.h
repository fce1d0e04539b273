// A small option parser for the `xfeat` subcommands: `--name value`, `--flag`, positionals.
// Unknown options are errors, so a typo never silently falls back to a default.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "xfeat/status.h"

namespace xfeat::cli {

struct OptionSpec {
  const char* name;  // "--top-k"
  bool takes_value;
};

class CommandLine {
 public:
  Status parse(int argc, char** argv, const std::vector<OptionSpec>& specs);

  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const;
  // Integer option within [lo, hi]; `fallback` when absent.
  Status get_int(const std::string& name, int fallback, int lo, int hi, int* out) const;
  Status get_float(const std::string& name, float fallback, float lo, float hi, float* out) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positionals_;
};

}  // namespace xfeat::cli
