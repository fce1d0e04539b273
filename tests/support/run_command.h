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
#include <vector>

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

// Cross builds run their tests under an emulator (CMAKE_CROSSCOMPILING_EMULATOR: qemu-aarch64),
// but std::system's /bin/sh is the build host's, which cannot execute a target binary itself
// without binfmt_misc. So when the command starts with a program of the test's own architecture
// (an ELF file with its e_machine: the CLI, the generator), it is prefixed with the emulator:
// tests/CMakeLists.txt defines XFEAT_TEST_EMULATOR for cross builds ("qemu-aarch64 -cpu cortex-a53
// -L /usr/aarch64-linux-gnu"); the environment variable of the same name overrides it (empty:
// run directly, as on the board itself). Only the first program of a command is considered:
// put build programs first, not inside pipelines.
inline bool is_own_architecture_elf(const std::string& path) {
#if defined(__aarch64__)
  constexpr unsigned kOwnMachine = 183;  // EM_AARCH64
#elif defined(__x86_64__)
  constexpr unsigned kOwnMachine = 62;   // EM_X86_64
#else
  constexpr unsigned kOwnMachine = 0xffff;
#endif
  std::ifstream f(path, std::ios::binary);
  unsigned char h[20] = {};
  if (!f.read(reinterpret_cast<char*>(h), sizeof h)) return false;
  if (h[0] != 0x7f || h[1] != 'E' || h[2] != 'L' || h[3] != 'F') return false;
  const unsigned machine = h[5] == 2 ? (h[18] << 8 | h[19]) : (h[18] | h[19] << 8);  // EI_DATA: endianness
  return machine == kOwnMachine;
}

inline std::string with_emulator(const std::string& command) {
#ifdef XFEAT_TEST_EMULATOR
  const char* env = std::getenv("XFEAT_TEST_EMULATOR");
  const std::string emulator = env ? env : XFEAT_TEST_EMULATOR;
  if (emulator.empty()) return command;
  // The first word that is not a VAR=value assignment, unquoted.
  size_t begin = 0;
  for (;;) {
    begin = command.find_first_not_of(" \t", begin);
    if (begin == std::string::npos) return command;
    const size_t end = command.find_first_of(" \t", begin);
    const std::string word = command.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    if (word.find('=') != std::string::npos && word.find('/') > word.find('=')) {
      if (end == std::string::npos) return command;
      begin = end;
      continue;
    }
    std::string program = word;
    if (program.size() >= 2 && (program.front() == '\'' || program.front() == '"') && program.back() == program.front())
      program = program.substr(1, program.size() - 2);
    if (!is_own_architecture_elf(program)) return command;
    return command.substr(0, begin) + emulator + " " + command.substr(begin);
  }
#else
  return command;
#endif
}

// The same for a program started without a shell (posix_spawn, exec): argv with the emulator's
// words in front when argv[0] is a program of the test's own architecture.
inline std::vector<std::string> with_emulator(const std::vector<std::string>& argv) {
#ifdef XFEAT_TEST_EMULATOR
  const char* env = std::getenv("XFEAT_TEST_EMULATOR");
  const std::string emulator = env ? env : XFEAT_TEST_EMULATOR;
  if (emulator.empty() || argv.empty() || !is_own_architecture_elf(argv[0])) return argv;
  std::vector<std::string> out;
  std::istringstream words(emulator);
  for (std::string w; words >> w;) out.push_back(w);
  // posix_spawn and execv take a path: look a bare emulator name up on PATH.
  if (!out.empty() && out[0].find('/') == std::string::npos) {
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path ? path : "/usr/bin:/bin");
    for (std::string dir; std::getline(dirs, dir, ':');) {
      const std::string candidate = (dir.empty() ? "." : dir) + "/" + out[0];
      if (::access(candidate.c_str(), X_OK) == 0) {
        out[0] = candidate;
        break;
      }
    }
  }
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
#else
  return argv;
#endif
}

inline CommandResult run_command(const std::string& command) {
  static int counter = 0;
  const std::string base = make_temp_dir("cmd") + "/" + std::to_string(counter++);
  CommandResult r;
  const int status =
      std::system((with_emulator(command) + " >" + base + ".out 2>" + base + ".err </dev/null").c_str());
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
