#!/bin/bash
# Acceptance check of the TCP match sink under a stalled client:
#
#   "1000 frames streamed to a stalled TCP client and to a normal one: the normal one receives
#    every frame, the pipeline keeps its frame rate, and the stalled client's losses are counted."
#
# Renders FRAMES synthetic frames (scripts/make_synthetic_sequence.py, no dataset material), then
# runs `xfeat track --source images:DIR --out tcp://127.0.0.1:PORT --top-k 512` twice on loopback:
#   1. with no client (the baseline frame rate);
#   2. with a reading client (counts and parses every JSONL frame) and a stalled client (connects
#      with a small receive buffer and never reads).
# Prints the frames the reading client got (it must get every frame sent after it connected), the
# FPS of both runs, and the stalled client's losses from the run's final summary. Exit status 0
# when all three criteria hold. Not part of ctest: it takes ~FRAMES x 70 ms per run on a board.
#
#   bench/stream_stall_check.sh [--frames N] [--size WxH] [--xfeat PATH] [--keep DIR]
#
# Environment: FPS_TOLERANCE (default 0.9: run 2 must reach 90% of run 1's FPS), PYTHON (a
# python3 with numpy; default /usr/bin/python3, then python3).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
frames=1000
size=480x360
xfeat="$root/build/bin/xfeat"
keep=""
while [ $# -gt 0 ]; do
  case "$1" in
    --frames) frames=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --xfeat) xfeat=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "stream_stall_check.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ -x "$xfeat" ] || { echo "stream_stall_check.sh: no xfeat binary at $xfeat (build first, or --xfeat PATH)" >&2; exit 2; }

python=${PYTHON:-}
if [ -z "$python" ]; then
  for p in /usr/bin/python3 python3; do
    if "$p" -c 'import numpy' 2>/dev/null; then python=$p; break; fi
  done
fi
[ -n "$python" ] || { echo "stream_stall_check.sh: needs python3 with numpy (apt-get install python3-numpy)" >&2; exit 2; }

work=${keep:-$(mktemp -d /tmp/xfeat_stall_XXXXXX)}
mkdir -p "$work"
[ -n "$keep" ] || trap 'rm -rf "$work"' EXIT

echo "== rendering $frames synthetic $size frames into $work/frames"
if [ "$(ls "$work/frames" 2>/dev/null | wc -l)" -ne "$frames" ]; then
  rm -rf "$work/frames"
  "$python" "$root/scripts/make_synthetic_sequence.py" "$work/frames" --frames "$frames" --size "$size"
fi

# The driver: runs xfeat, connects the clients once the sink listens, bounds everything in time.
cat > "$work/driver.py" <<'PY'
import json, re, socket, subprocess, sys, threading, time

xfeat, source, mode, frames = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
TIME_LIMIT = 60 + frames * 1.0  # seconds: generous for a slow board, still bounded


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def connect(port, rcvbuf=0):
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        s = socket.socket()
        if rcvbuf:
            s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
        try:
            s.connect(("127.0.0.1", port))
            return s
        except OSError:
            s.close()
            time.sleep(0.005)
    raise RuntimeError("could not connect")


for attempt in range(5):
    port = free_port()
    proc = subprocess.Popen([xfeat, "track", "--source", source, "--out", f"tcp://127.0.0.1:{port}",
                             "--top-k", "512", "--quiet"],
                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    err_lines = []
    listening = threading.Event()

    def pump():
        for line in proc.stderr:
            err_lines.append(line)
            if ": listening" in line:
                listening.set()
        listening.set()

    pump_thread = threading.Thread(target=pump, daemon=True)
    pump_thread.start()
    listening.wait(30)
    if proc.poll() is not None and any("cannot listen" in l for l in err_lines):
        continue  # someone took the port meanwhile
    break

received = []      # frame indices the reading client got, in order
reader_error = []
reader_port = [None]
stalled = None
if mode == "clients":
    def read_all():
        try:
            s = connect(port)
            reader_port[0] = s.getsockname()[1]
            s.settimeout(TIME_LIMIT)
            for line in s.makefile("rb"):
                if not line.endswith(b"\n"):
                    reader_error.append("partial last line")
                    break
                received.append(json.loads(line)["frame"])
        except Exception as e:  # reported, not hidden
            reader_error.append(repr(e))

    reader = threading.Thread(target=read_all, daemon=True)
    reader.start()
    stalled = connect(port, rcvbuf=4096)  # never read

try:
    rc = proc.wait(TIME_LIMIT)
except subprocess.TimeoutExpired:
    proc.kill()
    rc = "killed (timeout)"
pump_thread.join(5)
if stalled is not None:
    stalled_port = stalled.getsockname()[1]
    stalled.close()
    reader.join(30)
err = "".join(err_lines)

summary = re.search(r"(\d+) frames in ([\d.]+) s \(([\d.]+) FPS\).*?: (\d+) frames sent, (\d+) lost by slow clients", err)
result = {"exit": rc, "stderr": err}
if summary:
    result.update(frames=int(summary[1]), seconds=float(summary[2]), fps=float(summary[3]),
                  sent_total=int(summary[4]), lost_total=int(summary[5]))
if mode == "clients":
    def client_counts(p):
        # The summary's per-client line, else the sink's close log line for that client.
        m = re.search(rf"client \d+ 127\.0\.0\.1:{p}: (\d+) sent, (\d+) lost", err)
        if m:
            return {"sent": int(m[1]), "lost": int(m[2]), "from": "summary"}
        m = re.search(rf"client \d+ \(127\.0\.0\.1:{p}\) closed: (\d+) frames sent, (\d+) dropped", err)
        if m:
            return {"sent": int(m[1]), "lost": int(m[2]), "from": "sink close log"}
        return None
    result.update(received=len(received), first=received[0] if received else None,
                  last=received[-1] if received else None,
                  gaps=sum(1 for a, b in zip(received, received[1:]) if b != a + 1),
                  reader_error=reader_error, reader=client_counts(reader_port[0]),
                  stalled=client_counts(stalled_port))
print(json.dumps(result))
PY

run() {  # mode -> JSON result on stdout
  "$python" "$work/driver.py" "$xfeat" "images:$work/frames" "$1" "$frames"
}

echo "== run 1: $frames frames, no client"
base=$(run none)
echo "== run 2: $frames frames, a reading client and a stalled client"
with=$(run clients)

"$python" - "$base" "$with" "${FPS_TOLERANCE:-0.9}" <<'PY'
import json, sys
base, with_, tol = json.loads(sys.argv[1]), json.loads(sys.argv[2]), float(sys.argv[3])
ok = True
def check(cond, what):
    global ok
    ok &= bool(cond)
    print(("PASS " if cond else "FAIL ") + what)
for name, r in (("run 1 (no client)", base), ("run 2 (clients)", with_)):
    if r.get("exit") != 0 or "fps" not in r:
        print(f"{name}: xfeat exit {r.get('exit')}\n{r.get('stderr')}")
        sys.exit(1)
print(f"run 1, no client:         {base['frames']} frames, {base['fps']:.2f} FPS")
print(f"run 2, reading + stalled: {with_['frames']} frames, {with_['fps']:.2f} FPS "
      f"(sink: {with_['sent_total']} frame sends, {with_['lost_total']} lost by slow clients)")
n = with_["frames"]
first = with_["first"]
print(f"reading client: {with_['received']} frames received, frames {first}..{with_['last']}, "
      f"{with_['gaps']} gaps{', error: ' + '; '.join(with_['reader_error']) if with_['reader_error'] else ''}")
st = with_["stalled"]
print("stalled client: " + (f"{st['sent']} frames queued/sent, {st['lost']} lost (from the {st['from']})"
                            if st else "no per-client counts in the output"))
rd = with_["reader"]
if rd:
    print(f"reading client per sink: {rd['sent']} sent, {rd['lost']} lost (from the {rd['from']})")
check(first is not None and with_["received"] == n - first and with_["last"] == n - 1 and with_["gaps"] == 0
      and not with_["reader_error"], "the reading client got every frame sent after it connected")
check(with_["fps"] >= tol * base["fps"], f"frame rate with the stalled client >= {tol:.0%} of the baseline "
      f"({with_['fps']:.2f} vs {base['fps']:.2f} FPS)")
check(st is not None and st["lost"] > 0 and st["sent"] + st["lost"] <= n,
      "the stalled client's losses are counted per client")
check(with_["lost_total"] > 0, "the run summary counts frames lost by slow clients")
sys.exit(0 if ok else 1)
PY
