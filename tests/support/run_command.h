// Runs a program of the build (the CLI, the generator) as a user would, capturing its exit
// status, standard output and standard error.
#pragma once

#include <dirent.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace xfeat::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A fresh empty directory under TMPDIR, unique per call.
inline std::string make_temp_dir(const std::string& tag) {
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/xfeat_" + tag + "_XXXXXX";
  char* dir = ::mkdtemp(&templ[0]);
  return dir ? std::string(dir) : std::string();
}

inline CommandResult run_command(const std::string& command) {
  static int counter = 0;
  const std::string base = make_temp_dir("cmd") + "/" + std::to_string(counter++);
  CommandResult r;
  const int status = std::system((command + " >" + base + ".out 2>" + base + ".err </dev/null").c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  return r;
}

// Number of entries in a directory, "." and ".." excluded (used to prove "no partial output").
inline int count_entries(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) return -1;
  int n = 0;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name != "." && name != "..") ++n;
  }
  ::closedir(d);
  return n;
}

}  // namespace xfeat::testing
