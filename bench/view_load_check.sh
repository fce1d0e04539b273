#!/bin/bash
# Acceptance check of the live view under load (issue 13):
#
#   "1000 frames with 5 viewers connected, one of them stalled: tracking FPS within 5% of the run
#    without viewers, no tracking frame lost, the stalled viewer's losses counted."
#
# Runs `xfeat track --source images:$XFEAT_SHARED/data/tum_fr2_desk --loop --max-frames FRAMES
# --top-k 512 --out FILE` four times, in the order A B B A (a drifting machine load then weighs on
# both sides alike):
#   A. without --view (the baseline);
#   B. with --view 127.0.0.1:PORT and 5 viewers, each as a browser does it: one /stream.mjpg and one
#      /tracks connection. Four read everything (counting JPEG parts and track events); the fifth
#      connects with 4 kB receive buffers and never reads (stalled).
# Checks: mean FPS of B >= (1 - FPS_TOLERANCE) x mean of A; every stream file holds frames 0..FRAMES-1,
# each once, in order (no tracking frame lost); the stalled viewer's streams show losses in the
# server's per-stream log lines, and the summary counts frames lost by slow clients. Prints the
# view's own cost: JPEG size and time (server thread), publish time per frame (tracking thread),
# and each run's CPU time per frame (all threads), which load disturbs less than the frame rate.
# Not part of ctest: each run takes FRAMES / FPS seconds.
#
#   bench/view_load_check.sh [--frames N] [--xfeat PATH]
#
# Environment: XFEAT_SHARED (default ../shared), FPS_TOLERANCE (default 0.05), PYTHON (python3).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
frames=1000
xfeat="$root/build/bin/xfeat"
while [ $# -gt 0 ]; do
  case "$1" in
    --frames) frames=$2; shift 2 ;;
    --xfeat) xfeat=$2; shift 2 ;;
    -h|--help) sed -n '2,27p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "view_load_check.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ -x "$xfeat" ] || { echo "view_load_check.sh: no xfeat binary at $xfeat (build first, or --xfeat PATH)" >&2; exit 2; }
shared=${XFEAT_SHARED:-$root/../shared}
sequence="$shared/data/tum_fr2_desk"
[ -d "$sequence" ] || { echo "view_load_check.sh: shared data missing: $sequence (set XFEAT_SHARED)" >&2; exit 2; }
python=${PYTHON:-python3}
work=$(mktemp -d /tmp/xfeat_view_load_XXXXXX)
trap 'rm -rf "$work"' EXIT

cat > "$work/driver.py" <<'PY'
import json, os, re, socket, subprocess, sys, threading, time

xfeat, sequence, frames, out, mode = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5]
VIEWERS = 5
args = [xfeat, "track", "--source", f"images:{sequence}", "--loop", "--max-frames", str(frames),
        "--top-k", "512", "--out", out, "--quiet"]
if mode == "viewers":
    args += ["--view", "127.0.0.1:0"]
proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
err_lines, url = [], []
ready = threading.Event()

def pump():
    for line in proc.stderr:
        err_lines.append(line)
        m = re.search(r"live view at http://([\d.]+):(\d+)/", line)
        if m:
            url.append((m[1], int(m[2])))
            ready.set()
    ready.set()

threading.Thread(target=pump, daemon=True).start()
counts = []  # per reading stream: [path, messages]
stalled = []

def stream(host, port, path, rcvbuf=0):
    s = socket.socket()
    if rcvbuf:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
    s.connect((host, port))
    s.sendall(f"GET {path} HTTP/1.1\r\nHost: {host}\r\n\r\n".encode())
    return s

def read(s, entry, marker):
    tail = b""
    while True:
        try:
            data = s.recv(65536)
        except OSError:
            return
        if not data:
            return
        chunk = tail + data
        entry[1] += chunk.count(marker)
        tail = chunk[-len(marker) + 1:]

if mode == "viewers":
    ready.wait(120)
    host, port = url[0]
    for v in range(VIEWERS - 1):
        for path, marker in (("/stream.mjpg", b"--xfeatframe\r\n"), ("/tracks", b"event: tracks\n")):
            entry = [path, 0]
            counts.append(entry)
            threading.Thread(target=read, args=(stream(host, port, path), entry, marker), daemon=True).start()
    stalled = [stream(host, port, p, rcvbuf=4096) for p in ("/stream.mjpg", "/tracks")]
    stalled_ports = [s.getsockname()[1] for s in stalled]
# wait4: the run's CPU time too (user + system, every thread: the view's server thread included),
# which a loaded machine disturbs less than the frame rate.
_, status, usage = os.wait4(proc.pid, 0)
rc = os.waitstatus_to_exitcode(status)
time.sleep(0.5)
err = "".join(err_lines)
m = re.search(r"(\d+) frames in ([\d.]+) s \(([\d.]+) FPS\)", err)
result = {"exit": rc, "stderr": err, "frames": int(m[1]), "fps": float(m[3]),
          "cpu_ms": (usage.ru_utime + usage.ru_stime) * 1000 / max(1, int(m[1]))}
with open(out) as f:
    indices = [json.loads(line)["frame"] for line in f]
result["stream_ok"] = indices == list(range(frames))
result["stream_frames"] = len(indices)
if mode == "viewers":
    v = re.search(r"view \S+: (\d+) view frames \(JPEG ([\d.]+) kB, ([\d.]+) ms each.*?(\d+) sent over (\d+) stream "
                  r"connections, (\d+) lost by slow clients.*?; ([\d.]+) us per frame", err)
    result.update(view_frames=int(v[1]), jpeg_kb=float(v[2]), jpeg_ms=float(v[3]), sent=int(v[4]),
                  connections=int(v[5]), lost=int(v[6]), publish_us=float(v[7]))
    result["readers"] = counts
    stalled_log = []
    for p in stalled_ports:
        s = re.search(rf"127\.0\.0\.1:{p} (\S+) closed after ([\d.]+) s: (\d+) sent, (\d+) lost", err)
        stalled_log.append(dict(path=s[1], seconds=float(s[2]), sent=int(s[3]), lost=int(s[4])) if s else None)
    result["stalled"] = stalled_log
print(json.dumps(result))
PY

# In A B B A order, so a machine whose load drifts during the check weighs on both sides alike.
runs=()
for mode in none viewers viewers none; do
  echo "== run $((${#runs[@]} + 1)): $frames frames, $([ $mode = none ] && echo "no --view" || echo "--view with 5 viewers (4 reading, 1 stalled)")"
  runs+=("$("$python" "$work/driver.py" "$xfeat" "$sequence" "$frames" "$work/run${#runs[@]}.jsonl" $mode)")
done

"$python" - "${FPS_TOLERANCE:-0.05}" "$frames" "${runs[@]}" <<'PY'
import json, sys
tol, frames = float(sys.argv[1]), int(sys.argv[2])
runs = [json.loads(a) for a in sys.argv[3:]]
ok = True
def check(cond, what):
    global ok
    ok &= bool(cond)
    print(("PASS " if cond else "FAIL ") + what)
for i, r in enumerate(runs):
    if r["exit"] != 0:
        print(f"run {i + 1}: xfeat exit {r['exit']}\n{r['stderr']}")
        sys.exit(1)
    print(f"run {i + 1}, {'5 viewers' if 'view_frames' in r else 'no view  '}: {r['frames']} frames, {r['fps']:.2f} FPS, "
          f"{r['cpu_ms']:.1f} ms CPU per frame")
bases = [r for r in runs if "view_frames" not in r]
views = [r for r in runs if "view_frames" in r]
mean = lambda rs, k: sum(r[k] for r in rs) / len(rs)
base = {"fps": mean(bases, "fps"), "cpu_ms": mean(bases, "cpu_ms"), "stream_ok": all(r["stream_ok"] for r in bases)}
print(f"mean: {base['fps']:.2f} FPS without, {mean(views, 'fps'):.2f} FPS with viewers "
      f"({mean(views, 'fps') / base['fps'] - 1:+.1%}); CPU per frame {base['cpu_ms']:.1f} ms without, "
      f"{mean(views, 'cpu_ms'):.1f} ms with ({mean(views, 'cpu_ms') / base['cpu_ms'] - 1:+.1%})")
w = dict(views[0])
w["fps"] = mean(views, "fps")
w["stream_ok"] = all(r["stream_ok"] for r in views)
print(f"view: {w['view_frames']} view frames, JPEG {w['jpeg_kb']:.1f} kB in {w['jpeg_ms']:.2f} ms (server thread); "
      f"publish {w['publish_us']:.1f} us per tracked frame (tracking thread); {w['sent']} messages sent over "
      f"{w['connections']} stream connections, {w['lost']} lost by slow clients")
for path, n in w["readers"]:
    print(f"  reading viewer {path}: {n} messages")
for s in w["stalled"]:
    print("  stalled viewer " + (f"{s['path']}: {s['sent']} sent, {s['lost']} lost (closed after {s['seconds']} s)"
                                 if s else "stream: no log line"))
check(w["fps"] >= (1 - tol) * base["fps"], f"tracking FPS with viewers within {tol:.0%} of the baseline")
check(base["stream_ok"] and w["stream_ok"], f"no tracking frame lost: every stream holds frames 0..{frames - 1} in order")
check(all(s and s["lost"] > 0 for r in views for s in r["stalled"]), "the stalled viewer's losses are counted (per stream)")
check(all(r["lost"] >= sum(s["lost"] for s in r["stalled"] if s) for r in views), "the summaries count them")
check(all(n > 0 for r in views for _, n in r["readers"]), "every reading viewer received frames and tracks")
sys.exit(0 if ok else 1)
PY
