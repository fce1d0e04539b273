#!/usr/bin/env bash
# The installed library, as a board project sees it (issue 12's acceptance):
#  1. cmake --install of the host build into a staging prefix;
#  2. firmware_examples/embed_minimal, copied out of the source tree, built against the staging
#     prefix with find_package(xfeat-edge), run on the TUM frames: its tracks equal `xfeat track`'s;
#     then a program with its own model (xfeat_generate_model, 320x240, the installed xfeat-codegen);
#  3. the same program built with `pkg-config --cflags --libs xfeat-edge`: the same tracks;
#  4. the Python example against the staged module prints tracks for every frame;
#  5. cpack's amd64 .deb, extracted (dpkg-deb -x) into a scratch root: its `xfeat version` runs and
#     its `xfeat track` gives the same tracks;
#  6. cpack's arm64 .deb from the aarch64 cross build: Architecture arm64, an aarch64 ELF xfeat;
#  7. the source tree as a subproject (add_subdirectory) of a Debug project with its own output
#     folder: configured only, it leaves the parent's build type, output folder and tests alone.
#
#   HOST_BUILD=build CROSS_BUILD=build-aarch64 scripts/test-install.sh   # what .ci/run runs
#   SKIP_CROSS=1 scripts/test-install.sh                                  # without step 6
#
# Existing build directories are reused (configured if missing, as scripts/test-aarch64.sh does);
# the work goes into $HOST_BUILD/test-install.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
host="$(mkdir -p "${HOST_BUILD:-build}" && cd "${HOST_BUILD:-build}" && pwd)"
cross="${CROSS_BUILD:-build-aarch64}"
jobs="${JOBS:-2}"
werror="${WERROR:-OFF}"
export XFEAT_SHARED="${XFEAT_SHARED:-$(cd .. && pwd)/shared}"
tum="$XFEAT_SHARED/data/tum_fr2_desk"
[ -d "$tum" ] || { echo "test-install.sh: TUM frames not found at $tum" >&2; exit 1; }
work="$host/test-install"
rm -rf "$work"
mkdir -p "$work"
start=$(date +%s)
fail() { echo "test-install.sh: FAIL: $*" >&2; exit 1; }
ok() { echo "test-install.sh: ok: $*"; }
# The tracks of a match stream without its one timing field (latency_ms differs run to run).
tracks_of() { sed -E 's/"latency_ms":[^,]*,//' "$1"; }
same_tracks() {  # expected actual what
  [ -s "$1" ] || fail "$3: no reference stream"
  cmp -s <(tracks_of "$1") <(tracks_of "$2") || { diff <(tracks_of "$1") <(tracks_of "$2") | head -5; fail "$3: tracks differ from xfeat track's"; }
  ok "$3: $(wc -l < "$2") frames, tracks equal xfeat track's"
}

[ -f "$host/CMakeCache.txt" ] ||
  cmake -S . -B "$host" -G Ninja -DCMAKE_BUILD_TYPE=Release -DXFEAT_WERROR="$werror" -DXFEAT_SHARED="$XFEAT_SHARED"
# What is installed (CI's `make test` has built everything else already).
cmake --build "$host" -j "$jobs" --target xfeat xfeat-codegen
if grep -q "^build python/xfeat_edge" "$host/build.ninja" 2>/dev/null; then  # built with pybind11
  cmake --build "$host" -j "$jobs" --target xfeat_edge
fi
"$host/bin/xfeat" track --source "images:$tum" --out "$work/xfeat.jsonl" --quiet 2>/dev/null

# 1. staging install
stage="$work/stage"
cmake --install "$host" --prefix "$stage" > "$work/install.log"
for f in bin/xfeat bin/xfeat-codegen include/xfeat/extractor.h include/xfeat/pipeline.h; do
  [ -e "$stage/$f" ] || fail "cmake --install did not install $f"
done
config=$(find "$stage" -name xfeat-edgeConfig.cmake | head -1)
pc=$(find "$stage" -name xfeat-edge.pc | head -1)
[ -n "$config" ] && [ -n "$pc" ] || fail "no xfeat-edgeConfig.cmake or xfeat-edge.pc under $stage"
ok "installed into $stage ($(find "$stage" -type f | wc -l) files)"

# 2. find_package, from a copy that cannot see the source tree
src="$work/embed_minimal"
mkdir -p "$src"
cp firmware_examples/embed_minimal/main.cc firmware_examples/embed_minimal/CMakeLists.txt "$src/"
cmake -S "$src" -B "$work/embed_build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$stage" \
  > "$work/embed_configure.log" 2>&1 || { tail -20 "$work/embed_configure.log"; fail "find_package(xfeat-edge)"; }
cmake --build "$work/embed_build" > "$work/embed_build.log" 2>&1 || { tail -20 "$work/embed_build.log"; fail "embed_minimal build"; }
[ "$(wc -l < "$src/main.cc")" -le 40 ] || fail "embed_minimal/main.cc is over 40 lines"
"$work/embed_build/embed_minimal" "images:$tum" > "$work/embed_find_package.jsonl" 2> "$work/embed.err"
cat "$work/embed.err"
same_tracks "$work/xfeat.jsonl" "$work/embed_find_package.jsonl" "embed_minimal (find_package)"

# 2b. a model of the program's own frame size, made by the installed xfeat-codegen
gen="$work/own_model"
mkdir -p "$gen"
cat > "$gen/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.25)
project(own_model LANGUAGES CXX)
find_package(xfeat-edge REQUIRED)
xfeat_generate_model(TARGET my_model FRAME_SIZE 320x240 ISA generic WEIGHTS "$XFEAT_SHARED/weights/xfeat.pt")
add_executable(own_model main.cc)
target_link_libraries(own_model PRIVATE my_model xfeat::runtime)
CMAKE
cat > "$gen/main.cc" <<'CC'
#include <cstdio>
#include <vector>

#include "xfeat/extractor.h"
#include "xfeat_model.h"

int main() {
  const xfeat::GraphDesc& graph = xfeat::model::default_graph();
  alignas(xfeat::model::kArenaAlignment) static uint8_t arena[xfeat::model::kDefaultArenaBytes];
  xfeat::Extractor extractor(graph, arena, sizeof arena);
  if (!extractor.initialization_status()) return std::puts(extractor.initialization_status().message()), 1;
  std::vector<uint8_t> frame(static_cast<size_t>(graph.frame_w) * graph.frame_h);
  for (size_t i = 0; i < frame.size(); ++i) frame[i] = static_cast<uint8_t>((i * 2654435761u) >> 24);
  xfeat::Features features;
  const xfeat::Status s = extractor.extract(frame.data(), graph.frame_w, features);
  std::printf("%dx%d %s: %d keypoints\n", graph.frame_w, graph.frame_h, s.message(), features.count);
  return s && features.count > 0 ? 0 : 1;
}
CC
cmake -S "$gen" -B "$gen/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$stage" \
  > "$work/own_model_configure.log" 2>&1 || { tail -20 "$work/own_model_configure.log"; fail "xfeat_generate_model configure"; }
cmake --build "$gen/build" -j "$jobs" > "$work/own_model_build.log" 2>&1 ||
  { tail -20 "$work/own_model_build.log"; fail "xfeat_generate_model build"; }
"$gen/build/own_model" | grep -q "^320x240 ok" || fail "the generated 320x240 model does not run"
ok "xfeat_generate_model: a 320x240 model from the installed xfeat-codegen, on the caller's arena"

# 3. pkg-config
export PKG_CONFIG_PATH="$(dirname "$pc")"
# shellcheck disable=SC2046
c++ -std=c++17 -O2 "$src/main.cc" -o "$work/embed_pkg_config" $(pkg-config --cflags --libs xfeat-edge)
"$work/embed_pkg_config" "images:$tum" > "$work/embed_pkg_config.jsonl" 2>/dev/null
same_tracks "$work/xfeat.jsonl" "$work/embed_pkg_config.jsonl" "embed_minimal (pkg-config)"
unset PKG_CONFIG_PATH

# 4. the Python example against the staged module
module=$(find "$stage" -name 'xfeat_edge*.so' | head -1)
if [ -n "$module" ]; then
  frames=$(wc -l < "$work/xfeat.jsonl")  # frames xfeat track read; the first has no tracks
  PYTHONPATH="$(dirname "$module")" /usr/bin/python3 firmware_examples/embed_minimal/embed_minimal.py "images:$tum" \
    > "$work/embed_python.txt"
  seen=$(awk '{print $1}' "$work/embed_python.txt" | sort -u | wc -l)
  [ "$seen" -ge $((frames - 1)) ] || fail "embed_minimal.py printed tracks for $seen of $frames frames"
  ok "embed_minimal.py: tracks in $seen frames"
else
  fail "no xfeat_edge Python module installed"
fi

# 5. the amd64 .deb, run from a scratch root
(cd "$host" && cpack -G DEB -B "$work/packages" > "$work/cpack.log") || { tail "$work/cpack.log"; fail "cpack (host)"; }
deb=$(ls "$work/packages"/*_amd64.deb)
[ "$(dpkg-deb -f "$deb" Architecture)" = amd64 ] || fail "$deb: Architecture is not amd64"
ok "$(basename "$deb"): Depends: $(dpkg-deb -f "$deb" Depends)"
scratch="$work/deb_root"
dpkg-deb -x "$deb" "$scratch"
"$scratch/usr/bin/xfeat" version
"$scratch/usr/bin/xfeat" track --source "images:$tum" --out "$work/deb.jsonl" --quiet 2>/dev/null
same_tracks "$work/xfeat.jsonl" "$work/deb.jsonl" "xfeat of the amd64 .deb"
[ -f "$scratch/usr/lib/systemd/system/xfeat-live-tracker.service" ] || fail "the .deb has no systemd units"
grep -q "ExecStart=/usr/bin/xfeat " "$scratch/usr/lib/systemd/system/xfeat-live-tracker.service" ||
  fail "the packaged unit does not start /usr/bin/xfeat"

# 6. the arm64 .deb from the cross build
if [ "${SKIP_CROSS:-0}" != 1 ]; then
  if [ ! -f "$cross/CMakeCache.txt" ]; then
    cmake -S . -B "$cross" -G Ninja -DCMAKE_BUILD_TYPE=Release -DXFEAT_WERROR="$werror" \
      -DXFEAT_SHARED="$XFEAT_SHARED" -DCMAKE_TOOLCHAIN_FILE="$root/toolchains/aarch64-linux-gnu.cmake" \
      -DXFEAT_HOST_CODEGEN="$host/bin/xfeat-codegen"
  fi
  cmake --build "$cross" -j "$jobs" --target xfeat
  (cd "$cross" && cpack -G DEB -B "$work/packages_arm64" > "$work/cpack_arm64.log") ||
    { tail "$work/cpack_arm64.log"; fail "cpack (cross)"; }
  deb=$(ls "$work/packages_arm64"/*_arm64.deb)
  [ "$(dpkg-deb -f "$deb" Architecture)" = arm64 ] || fail "$deb: Architecture is not arm64"
  dpkg-deb -x "$deb" "$work/deb_root_arm64"
  file -L "$work/deb_root_arm64/usr/bin/xfeat" | grep -q "ARM aarch64" || fail "$deb: xfeat is not an aarch64 ELF"
  ok "$(basename "$deb"): Architecture arm64, xfeat an aarch64 ELF, Depends: $(dpkg-deb -f "$deb" Depends)"
fi
# 7. add_subdirectory: configure a parent project around the tree
parent="$work/parent"
mkdir -p "$parent"
cat > "$parent/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.25)
project(parent LANGUAGES C CXX)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY \${CMAKE_BINARY_DIR}/parent_bin)
add_subdirectory("$root" xfeat-edge)
add_executable(embed_minimal "$root/firmware_examples/embed_minimal/main.cc")
target_link_libraries(embed_minimal PRIVATE xfeat::pipeline xfeat::model)
if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug" OR NOT CMAKE_RUNTIME_OUTPUT_DIRECTORY MATCHES "parent_bin\$")
  message(FATAL_ERROR "xfeat-edge changed the parent's build type or output folder")
endif()
CMAKE
cmake -S "$parent" -B "$parent/build" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DXFEAT_SHARED="$XFEAT_SHARED" \
  > "$work/parent_configure.log" || { tail "$work/parent_configure.log"; fail "add_subdirectory configure"; }
grep -q "^CMAKE_BUILD_TYPE:STRING=Debug" "$parent/build/CMakeCache.txt" || fail "subproject forced the build type"
[ "$(cd "$parent/build" && ctest -N | grep -c 'Test #')" = 0 ] || fail "subproject added its tests to the parent"
compile=$(cd "$parent/build" && ninja -t commands embed_minimal | grep -- "-c .*firmware_examples/embed_minimal/main.cc")
case "$compile" in *-Wshadow*|*-Werror*) fail "subproject's warnings reached the parent's targets: $compile" ;; esac
ok "add_subdirectory: parent's build type, output folder, warnings and tests untouched"

echo "test-install.sh: all passed in $(($(date +%s) - start)) s"
