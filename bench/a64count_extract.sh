#!/usr/bin/env bash
# Instructions of one extraction as aarch64 code, counted under qemu-aarch64 by a64count
# (../shared/tools/a64count): the difference of `xfeat bench --extract-only --threads 1 --warmup 0`
# runs with --frames 2 and --frames 1, so loading, setup and exit cancel. Counts, not cycles:
# no Cortex-A53 timing model is applied (see a64count's README).
#
#   bench/a64count_extract.sh CROSS_BUILD [A64COUNT_DIR]
#
# CROSS_BUILD: an aarch64 build (scripts/test-aarch64.sh makes build-aarch64). A64COUNT_DIR: a
# writable copy of ../shared/tools/a64count (default /tmp/a64count-tool, copied on first use; the
# plugin is built there). Prints a64count's diff and one JSON line, also in CROSS_BUILD/a64count/.
set -euo pipefail
cross="$(cd "${1:?usage: a64count_extract.sh CROSS_BUILD [A64COUNT_DIR]}" && pwd)"
tool="${2:-/tmp/a64count-tool}"
shared="${XFEAT_SHARED:-$(cd "$(dirname "$0")/../.." && pwd)/shared}"
if [ ! -x "$tool/a64count" ]; then
  cp -r "$shared/tools/a64count" "$tool"
  chmod -R u+w "$tool"
fi
out="$cross/a64count"
mkdir -p "$out"
for n in 1 2; do
  XFEAT_SHARED="$shared" "$tool/a64count" --json "$out/extract_n$n.json" -E "XFEAT_SHARED=$shared" -- \
    "$cross/bin/xfeat" bench --extract-only --threads 1 --frames "$n" --warmup 0 --json > "$out/bench_n$n.json"
done
echo "== one extraction (--frames 2 minus --frames 1):"
"$tool/a64count" diff "$out/extract_n1.json" "$out/extract_n2.json" | tee "$out/extract_diff.txt"
python3 - "$out" <<'EOF'
import json, sys
d = sys.argv[1]
a, b = (json.load(open(f"{d}/extract_n{n}.json")) for n in (1, 2))
bench = json.load(open(f"{d}/bench_n2.json"))
print(json.dumps({"insns_per_extraction": b["insns"] - a["insns"], "simd_fp": b["simd_fp"] - a["simd_fp"],
                  "ldst": b["ldst"] - a["ldst"], "frame_size": bench["frame_size"], "image": bench["image"],
                  "keypoints": bench["keypoints"], "kernels": bench["kernels"]}))
EOF
