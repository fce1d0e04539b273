#!/usr/bin/env bash
# Installs every Debian 12 package that building and testing xfeat-edge needs (run as root, or
# with sudo available). Safe to run again: apt-get skips what is already there.
#   --with-reference   also the PyTorch reference pipeline's packages (python3-torch, opencv), for
#                      ../shared/tools/xfeat_reference.py, xfeat_eval.py and bench/reference_bench.py
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libgtest-dev                      # tests
  clang libclang-rt-14-dev          # libFuzzer targets
  libzip-dev                        # codegen: the checkpoint is a zip archive
  libonnx-dev libprotobuf-dev protobuf-compiler   # codegen: ONNX exports
  libstb-dev                        # PGM/PNG/JPEG reading and PNG writing
  libeigen3-dev                     # geometry (matching and tracking)
  python3 python3-numpy             # test fixtures and the evaluation scripts
)
reference=(python3-torch python3-opencv)

with_reference=0
for arg in "$@"; do
  case "$arg" in
    --with-reference) with_reference=1 ;;
    -h|--help) sed -n '2,6p' "$0"; exit 0 ;;
    *) echo "install-deps.sh: unknown option $arg" >&2; exit 2 ;;
  esac
done
[ "$with_reference" = 1 ] && packages+=("${reference[@]}")

sudo=""
if [ "$(id -u)" != 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps.sh: run as root or install sudo" >&2; exit 1; }
  sudo=sudo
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
