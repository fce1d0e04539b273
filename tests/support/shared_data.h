// Locating ../shared from tests. One setting, XFEAT_SHARED (environment; ctest sets it from the
// CMake cache). Without it a test is skipped on a developer machine but fails under CI=true, so
// CI can never pass by silently skipping the ground truth.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <sys/stat.h>

namespace xfeat::testing {

inline std::string shared_root() {
  const char* env = std::getenv("XFEAT_SHARED");
  return env && *env ? env : "../shared";
}

inline bool path_exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci && *ci && std::string(ci) != "0" && std::string(ci) != "false";
}

}  // namespace xfeat::testing

// Resolves `relative` under the shared root into `var`; skips (or fails in CI) when it is missing.
#define XFEAT_REQUIRE_SHARED(var, relative)                                                   \
  std::string var = ::xfeat::testing::shared_root() + "/" + (relative);                       \
  if (!::xfeat::testing::path_exists(var)) {                                                  \
    if (::xfeat::testing::running_in_ci()) {                                                  \
      FAIL() << "shared data missing in CI: " << var << " (set XFEAT_SHARED)";                \
    } else {                                                                                  \
      GTEST_SKIP() << "shared data missing: " << var << " (set XFEAT_SHARED)";               \
    }                                                                                         \
  }
