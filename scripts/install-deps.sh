#!/usr/bin/env bash
# Installs every Debian 12 package that building and testing xfeat-edge needs (run as root, or
# with sudo available). Safe to run again: apt-get skips what is already there.
#   --with-reference   also the PyTorch reference pipeline's packages (python3-torch, opencv), for
#                      ../shared/tools/xfeat_reference.py, xfeat_eval.py and bench/reference_bench.py
#   --cross-aarch64    also the aarch64 cross build and its emulated test run (scripts/test-aarch64.sh):
#                      Debian's cross g++, qemu-user (no binfmt_misc needed), GoogleTest's sources
#                      and the arm64 (multiarch) libpng and libjpeg-turbo; Eigen comes from the host
#                      packages above (see platform/, tests/)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libgtest-dev                      # tests
  clang libclang-rt-14-dev          # libFuzzer targets
  libzip-dev                        # codegen: the checkpoint is a zip archive
  libonnx-dev libprotobuf-dev protobuf-compiler   # codegen: ONNX exports
  libpng-dev libjpeg62-turbo-dev    # PNG/JPEG reading (untrusted input), PNG writing, the live view's JPEG frames
  libeigen3-dev                     # geometry (matching and tracking)
  chromium                          # live view's browser test (make test-browser)
  libcamera-dev                     # libcamera frame source (Raspberry Pi camera modules)
  python3 python3-numpy             # test fixtures and the evaluation scripts
  python3-dev python3-pybind11      # the xfeat_edge Python module (python/)
  dpkg-dev file                     # cpack's .deb (dpkg-shlibdeps) and scripts/test-install.sh
)
reference=(python3-torch python3-opencv)
cross_aarch64=(
  g++-aarch64-linux-gnu             # cross compiler, with libc6-dev-arm64-cross and libstdc++ for arm64
  qemu-user                         # qemu-aarch64: ctest's emulator in the cross build
  googletest                        # GoogleTest sources (/usr/src/googletest), built for the target
  libpng-dev:arm64 libjpeg62-turbo-dev:arm64   # the image decoders for the target (multiarch)
)

with_reference=0
with_cross=0
for arg in "$@"; do
  case "$arg" in
    --with-reference) with_reference=1 ;;
    --cross-aarch64) with_cross=1 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "install-deps.sh: unknown option $arg" >&2; exit 2 ;;
  esac
done
[ "$with_reference" = 1 ] && packages+=("${reference[@]}")
[ "$with_cross" = 1 ] && packages+=("${cross_aarch64[@]}")
# The browser test's driver (npm puppeteer-core) needs Node.js 18+ and npm: Debian's, unless the
# machine already has them (e.g. NodeSource's nodejs, which bundles npm and conflicts with Debian's).
command -v npm >/dev/null || packages+=(nodejs npm)

sudo=""
if [ "$(id -u)" != 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps.sh: run as root or install sudo" >&2; exit 1; }
  sudo=sudo
fi

# The arm64 packages need Debian's multiarch: arm64 added as a foreign architecture (once).
if [ "$with_cross" = 1 ] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
  $sudo dpkg --add-architecture arm64
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps.sh: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install-deps.sh: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
