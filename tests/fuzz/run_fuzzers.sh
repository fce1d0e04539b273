#!/usr/bin/env bash
# Builds every fuzzer with clang (libFuzzer + ASan + UBSan) and runs each for SECONDS on freshly
# generated seed corpora: the weight readers (checkpoint, ONNX, pickle) and the parsers of
# untrusted runtime input (images through io::decode_gray_image, PNM, EXIF orientation, JSONL
# and binary match streams, raw/V4L2 frame conversion, --source/--out URIs, the live view's HTTP requests).
#
#   tests/fuzz/run_fuzzers.sh [SECONDS [BUILD_DIR]]
#
# SECONDS (per target) defaults to 60; BUILD_DIR to build-fuzz in the checkout (kept between
# runs). Each target's final libFuzzer line (executions, cov:, exec/s) is printed, and a table of
# them at the end.
# Exits non-zero if a fuzzer finds a crash, leak or timeout; reproducers are kept in
# BUILD_DIR/fuzz-artifacts/ and replay with `BUILD_DIR/bin/fuzz_<reader> <file>`.
# XFEAT_SHARED / XFEAT_WEIGHTS in the environment are passed to the configure step.
set -euo pipefail

seconds="${1:-60}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${2:-$root/build-fuzz}"
# A build directory configured from another checkout cannot be reused: start it afresh.
if [[ -f "$build/CMakeCache.txt" ]] && ! grep -qxF "CMAKE_HOME_DIRECTORY:INTERNAL=$root" "$build/CMakeCache.txt"; then
  rm -rf "$build"
fi
# Inputs beyond 64 KiB only slow the search: every reader path is reachable with small files.
max_len=65536

configure_args=(-S "$root" -B "$build" -G Ninja
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DXFEAT_FUZZ=ON -DXFEAT_BUILD_TESTS=ON)
if [[ -n "${XFEAT_SHARED:-}" ]]; then
  configure_args+=("-DXFEAT_SHARED=$XFEAT_SHARED")
fi
shared_weights="${XFEAT_SHARED:-$root/../shared}/weights/xfeat.pt"
if [[ -n "${XFEAT_WEIGHTS:-}" ]]; then
  configure_args+=("-DXFEAT_WEIGHTS=$XFEAT_WEIGHTS")
elif [[ ! -e "$root/weights/xfeat.pt" && ! -e "$shared_weights" ]]; then
  # Configuring the tree wants weights for the generated model, which the fuzzers never build:
  # an empty stand-in satisfies the existence check and is never read.
  mkdir -p "$build"
  : > "$build/no-weights-needed.pt"
  configure_args+=("-DXFEAT_WEIGHTS=$build/no-weights-needed.pt")
fi

mkdir -p "$build"
CC=clang CXX=clang++ cmake "${configure_args[@]}" > "$build/configure.log" 2>&1 || {
  cat "$build/configure.log" >&2
  exit 1
}
cmake --build "$build" --target xfeat_fuzzers

corpora="$(mktemp -d "${TMPDIR:-/tmp}/xfeat-fuzz-corpus.XXXXXX")"
trap 'rm -rf "$corpora"' EXIT
mkdir -p "$build/fuzz-artifacts"
"$build/bin/xfeat_write_fuzz_seeds" "$corpora"

status=0
summary=()
for reader in checkpoint_reader onnx_reader pickle_reader image_file pnm_decode exif_orientation \
    jsonl_parser binary_decoder frame_converter source_uri http_request; do
  echo "== fuzz_${reader}: ${seconds}s, max_len ${max_len}, seeds: $(ls "$corpora/$reader" | wc -l)"
  if ! "$build/bin/fuzz_${reader}" "$corpora/$reader" \
      -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$build/fuzz-artifacts/${reader}-" -print_final_stats=1 \
      > "$build/fuzz-artifacts/${reader}.log" 2>&1; then
    status=1
    echo "!! fuzz_${reader} failed; log: $build/fuzz-artifacts/${reader}.log" >&2
    tail -n 40 "$build/fuzz-artifacts/${reader}.log" >&2
  else
    grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE" \
      "$build/fuzz-artifacts/${reader}.log" || true
    echo "   corpus grew to $(ls "$corpora/$reader" | wc -l) inputs, no crash"
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$build/fuzz-artifacts/${reader}.log")
    done_line=$(grep -E "^#[0-9]+.*DONE" "$build/fuzz-artifacts/${reader}.log" | tail -n 1)
    cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<< "$done_line")
    rate=$(sed -n 's/.* exec\/s: \([0-9]*\).*/\1/p' <<< "$done_line")
    summary+=("$(printf '%-18s %10s %8s %8s' "$reader" "${execs:-?}" "${cov:-?}" "${rate:-?}")")
  fi
done
echo "== fuzz summary (${seconds}s each): target, executions, cov, exec/s"
printf '%s\n' "${summary[@]}"
exit "$status"
