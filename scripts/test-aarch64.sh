#!/usr/bin/env bash
# The whole test suite as aarch64 (Cortex-A53) code: builds xfeat-codegen for the build host,
# cross-builds everything with toolchains/aarch64-linux-gnu.cmake, and runs ctest in the cross
# build, where CMAKE_CROSSCOMPILING_EMULATOR runs each test under `qemu-aarch64 -cpu cortex-a53`
# (and tests/support/run_command.h runs the CLI through it too). No binfmt_misc needed.
#
#   scripts/test-aarch64.sh                      # what `make test-aarch64` runs
#   HOST_BUILD=build CROSS_BUILD=build-aarch64 JOBS=2 WERROR=ON scripts/test-aarch64.sh [ctest args]
#
# Packages: scripts/install-deps.sh --cross-aarch64. The host build directory is shared with
# `make test` (only its xfeat-codegen target is built here); ctest arguments are passed on.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
host="${HOST_BUILD:-build}"
cross="${CROSS_BUILD:-build-aarch64}"
jobs="${JOBS:-2}"
werror="${WERROR:-OFF}"
export XFEAT_SHARED="${XFEAT_SHARED:-$(cd .. && pwd)/shared}"

for tool in aarch64-linux-gnu-g++ qemu-aarch64; do
  command -v "$tool" >/dev/null ||
    { echo "test-aarch64.sh: $tool not found (scripts/install-deps.sh --cross-aarch64)" >&2; exit 1; }
done

start=$(date +%s)
# Configure the host build only if it is not configured yet: `make test` owns its options.
[ -f "$host/CMakeCache.txt" ] ||
  cmake -S . -B "$host" -G Ninja -DCMAKE_BUILD_TYPE=Release -DXFEAT_WERROR="$werror" -DXFEAT_SHARED="$XFEAT_SHARED"
cmake --build "$host" --target xfeat-codegen

cmake -S . -B "$cross" -G Ninja -DCMAKE_BUILD_TYPE=Release -DXFEAT_WERROR="$werror" \
  -DXFEAT_SHARED="$XFEAT_SHARED" -DCMAKE_TOOLCHAIN_FILE="$root/toolchains/aarch64-linux-gnu.cmake" \
  -DXFEAT_HOST_CODEGEN="$(cd "$host" && pwd)/bin/xfeat-codegen"
cmake --build "$cross" -j "$jobs"
built=$(date +%s)

cd "$cross"
status=0
ctest --output-on-failure -j "$jobs" "$@" || status=$?
done_at=$(date +%s)
echo "test-aarch64.sh: build $((built - start)) s, tests under qemu $((done_at - built)) s"
exit $status
