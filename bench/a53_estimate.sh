#!/usr/bin/env bash
# Estimated Cortex-A53 cycles (../shared/tools/a53cycles: qemu-aarch64 -cpu cortex-a53 + LLVM's A53
# scheduling model; estimates, not measurements, see its README) of the aarch64 build's
#   extract  one extraction            xfeat bench --extract-only   --frames 2 minus --frames 1
#   match    one global MNN match call xfeat bench --match-only     (golden tum_00 x tum_05 keypoints)
#   e2e      one end-to-end frame      xfeat bench --end-to-end-only --frames 3 minus --frames 2
#            (extract + tracker update, as `xfeat track` per frame; frame 0 has nothing to match)
# at 1 and 4 threads (--threads T), each under `a53cycles --regions`, so the difference of the two
# runs cancels loading, setup and exit block by block. Reported per unit of work, stock and relaxed
# models: summed cycles (all threads' work), ms and FPS at A53_GHZ, and the critical path (est. wall
# cycles: each parallel region as its slowest thread, plus the serial main thread).
#
#   bench/a53_estimate.sh CROSS_BUILD [WORK...]    # WORK: extract match e2e (default: all three)
#
# CROSS_BUILD: an aarch64 build (scripts/test-aarch64.sh makes build-aarch64). env: XFEAT_SHARED
# (default ../shared), A53_THREADS ("1 4"), A53_GHZ (1.5), A53_OUT (CROSS_BUILD/a53cycles),
# A53_TOOL (a53cycles directory; default $XFEAT_SHARED/tools/a53cycles if its plugin is built,
# else a writable copy in /tmp/a53cycles-tool, where it is built on first use). Writes $A53_OUT/WORK/tT/ and
# $A53_OUT/summary.json; prints a table. Takes minutes per run on a loaded 2-core host.
set -euo pipefail
cross="$(cd "${1:?usage: a53_estimate.sh CROSS_BUILD [extract|match|e2e ...]}" && pwd)"
shift
works=("$@")
[ ${#works[@]} -gt 0 ] || works=(extract match e2e)
shared="${XFEAT_SHARED:-$(cd "$(dirname "$0")/../.." && pwd)/shared}"
read -r -a threads <<< "${A53_THREADS:-1 4}"
ghz="${A53_GHZ:-1.5}"
out="${A53_OUT:-$cross/a53cycles}"
tool="${A53_TOOL:-$shared/tools/a53cycles}"
if [ ! -f "$tool/a53prof.so" ]; then  # not built there: build a writable copy
  tool=/tmp/a53cycles-tool
  if [ ! -x "$tool/a53cycles" ]; then
    cp -r "$shared/tools/a53cycles" "$tool"
    chmod -R u+w "$tool"
  fi
fi

for work in "${works[@]}"; do
  case "$work" in
    extract) mode=--extract-only; frames=(1 2) ;;
    match) mode=--match-only; frames=(1 2) ;;
    e2e) mode=--end-to-end-only; frames=(2 3) ;;
    *) echo "a53_estimate.sh: unknown work '$work' (extract, match, e2e)" >&2; exit 1 ;;
  esac
  for t in "${threads[@]}"; do
    d="$out/$work/t$t"
    mkdir -p "$d"
    for n in "${frames[@]}"; do
      echo "== $work, T=$t: xfeat bench $mode --threads $t --frames $n --warmup 0"
      # --lib /lib: the cross libc before the arm64 multiarch one (toolchains/aarch64-linux-gnu.cmake)
      "$tool/a53cycles" --regions --no-aslr --ghz "$ghz" --top 10 -E "XFEAT_SHARED=$shared" --lib /lib \
        --profile "$d/n$n.profile" --json "$d/n$n.json" -- \
        "$cross/bin/xfeat" bench "$mode" --threads "$t" --frames "$n" --warmup 0 --json > "$d/report_n$n.txt"
      grep '^{' "$d/report_n$n.txt" > "$d/bench_n$n.json" || true
    done
    "$tool/a53cycles" diff "$d/n${frames[0]}.json" "$d/n${frames[1]}.json" --ghz "$ghz" --top 15 \
      --json "$d/diff.json" > "$d/diff.txt"
  done
done

python3 - "$out" "$ghz" "${threads[*]}" "${works[@]}" <<'EOF'
import json, os, sys
out, ghz, threads, works = sys.argv[1], float(sys.argv[2]), sys.argv[3].split(), sys.argv[4:]
what = {"extract": "one extraction", "match": "one MNN match call", "e2e": "one end-to-end frame"}
rows = []
for work in works:
    for t in threads:
        d = os.path.join(out, work, f"t{t}")
        diff = json.load(open(os.path.join(d, "diff.json")))
        bench = json.load(open(os.path.join(d, "bench_n1.json" if work != "e2e" else "bench_n2.json")))
        cp = diff.get("critical_path") or {}
        r = dict(work=work, threads=int(t), insns=diff["insns"], cycles=diff["cycles"],
                 cycles_relaxed=diff.get("cycles_relaxed"), wall=cp.get("wall_cycles"),
                 wall_relaxed=cp.get("wall_cycles_relaxed"), serial=cp.get("serial_cycles"),
                 regions=cp.get("regions"), aligned=cp.get("aligned"))
        if work == "match":
            r["keypoints"] = bench.get("keypoints")
        rows.append(r)
json.dump({"ghz": ghz, "rows": rows}, open(os.path.join(out, "summary.json"), "w"), indent=1)

def fmt(c):
    return f"{c / 1e6:.1f}M" if c else "-"
def ms_fps(c):
    return (f"{c / (ghz * 1e6):.1f}", f"{ghz * 1e9 / c:.1f}") if c else ("-", "-")
print(f"\nestimated Cortex-A53 cycles at {ghz} GHz, stock (relaxed); wall = critical path (--regions)")
print("| work | threads | est. cycles, all threads | critical path | ms | FPS |")
print("|---|---|---|---|---|---|")
for r in rows:
    label = what[r["work"]] + (f" ({r['keypoints'][0]} x {r['keypoints'][1]})" if r.get("keypoints") else "")
    wall, wall_rx = r["wall"] or r["cycles"], r["wall_relaxed"] or r["cycles_relaxed"]
    ms, fps = ms_fps(wall)
    ms_rx, fps_rx = ms_fps(wall_rx)
    print(f"| {label} | {r['threads']} | {fmt(r['cycles'])} ({fmt(r['cycles_relaxed'])}) | "
          f"{fmt(wall)} ({fmt(wall_rx)}) | {ms} ({ms_rx}) | {fps} ({fps_rx}) |")
print(f"\nwritten: {os.path.join(out, 'summary.json')}")
EOF
