#!/usr/bin/env bash
# One run, three implementations, one thread each, on this machine: ONNX Runtime's CPU provider on
# the backbone export (bench/ort_bench.js), `xfeat bench --threads 1` (its network part and the
# whole extraction), and the PyTorch reference pipeline (bench/reference_bench.py); then the
# ratios. Back to back, so they see the same machine load.
#
#   bench/compare_x86.sh BUILD [FRAMES]
#
# Needs onnxruntime-node outside the tree (NODE_PATH, default /tmp/ort/node_modules; see the
# header of bench/ort_bench.js) and python3-torch + python3-opencv (scripts/install-deps.sh
# --with-reference). What each times:
#   ort        backbone forward only (1x1x352x480 in; feats, keypoint logits, heatmap logits out)
#   xfeat      network = the generated graph (u8 in, /255, resize to 352, instance norm, backbone,
#              heads, softmax heatmap, L2-normalised descriptors); extract = network + keypoint
#              selection (NMS, top-k, descriptor sampling)
#   reference  detect_and_compute on one frame (the same work as extract, in PyTorch)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "${1:?usage: compare_x86.sh BUILD [FRAMES]}" && pwd)"
frames="${2:-50}"
export XFEAT_SHARED="${XFEAT_SHARED:-$(cd "$here/../.." && pwd)/shared}"
export NODE_PATH="${NODE_PATH:-/tmp/ort/node_modules}"
out="$(mktemp -d)"

node "$here/ort_bench.js" --runs "$frames" --threads 1 --json > "$out/ort.json"
"$build/bin/xfeat" bench --threads 1 --frames "$frames" --extract-only --json > "$out/xfeat.json"
/usr/bin/python3 "$here/reference_bench.py" --frames "$frames" --threads 1 --json > "$out/reference.json"

python3 - "$out" <<'EOF'
import json, os, platform, sys
d = sys.argv[1]
ort, xf, ref = (json.load(open(os.path.join(d, f + ".json"))) for f in ("ort", "xfeat", "reference"))
rows = [
    ("onnxruntime-node %s, backbone forward" % ort["version"], ort["forward_ms_median"]),
    ("xfeat network (%s)" % ", ".join(sorted({k.split("__")[1] for k in xf["kernels"]})), xf["network_ms_median"]),
    ("xfeat extract (network + keypoints)", xf["extract_ms_median"]),
    ("PyTorch %s reference detect_and_compute" % ref["torch"], ref["extract_ms_median"]),
]
print(f"x86-64, 1 thread, {platform.processor() or platform.machine()}, median of {xf['frames']} runs:")
for name, ms in rows:
    print(f"  {name:55s} {ms:9.2f} ms")
print(f"  xfeat network / ort forward      {xf['network_ms_median'] / ort['forward_ms_median']:6.2f}x")
print(f"  xfeat extract / ort forward      {xf['extract_ms_median'] / ort['forward_ms_median']:6.2f}x")
print(f"  reference / xfeat extract        {ref['extract_ms_median'] / xf['extract_ms_median']:6.2f}x")
print(json.dumps({"ort_forward_ms": ort["forward_ms_median"], "xfeat_network_ms": xf["network_ms_median"],
                  "xfeat_extract_ms": xf["extract_ms_median"], "reference_ms": ref["extract_ms_median"],
                  "kernels": xf["kernels"]}))
EOF
rm -rf "$out"
