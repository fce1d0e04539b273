// Tests of a cross build run under qemu-aarch64 (tests/CMakeLists.txt: XFEAT_TEST_EMULATOR),
// where one extraction takes seconds instead of tens of milliseconds: TCG emulates each NEON
// fused multiply-add with a softfloat call (30-50 ns per 4-lane FMLA on this CI's x86-64,
// against a cycle on a Cortex-A53), and the network is ~200M of them.
//
// The rule for shrinking a test there: a test that runs many frames to show a per-frame property
// (no allocation per frame, an invariant of every stream frame) runs fewer frames under
// emulation, never fewer kinds of check. Counts that grow with the number of frames scale with
// it; thresholds on a single frame do not change. Each use says what it shrinks.
//
//   const int frames = xfeat::testing::frames_for_run(/*native=*/20, /*emulated=*/4);
#pragma once

#include <cstdlib>

namespace xfeat::testing {

// True when this test binary is a cross build's and runs under its emulator. The environment
// variable XFEAT_TEST_EMULATOR="" (running a cross build's tests on the board itself, natively)
// turns it off, as it does for run_command().
inline bool running_under_emulator() {
#ifdef XFEAT_TEST_EMULATOR
  const char* env = std::getenv("XFEAT_TEST_EMULATOR");
  return !(env && *env == '\0');
#else
  return false;
#endif
}

// `native` frames normally, `emulated` under the emulator.
inline int frames_for_run(int native, int emulated) { return running_under_emulator() ? emulated : native; }

}  // namespace xfeat::testing
