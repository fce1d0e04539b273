#!/usr/bin/python3
"""Times the PyTorch reference pipeline (../shared/tools/xfeat_reference.py) the way `xfeat bench`
times ours: detect_and_compute on one 480x360 frame, warm-up frames first, median and p90 of N
frames, one thread unless --threads says otherwise. Needs Debian's python3-torch and python3-opencv
(scripts/install-deps.sh --with-reference).

  bench/reference_bench.py [--frames 50] [--threads 1] [--image FILE] [--json]
"""
import argparse, json, os, sys, time


def main():
    shared = os.environ.get("XFEAT_SHARED", os.path.join(os.path.dirname(__file__), "..", "..", "shared"))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--frames", type=int, default=50)
    ap.add_argument("--warmup", type=int, default=3)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--image", default=os.path.join(shared, "golden", "tum_00.pgm"))
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    sys.path.insert(0, os.path.join(shared, "tools"))
    try:
        import cv2, numpy as np, torch
        from xfeat_reference import XFeatReference
    except ImportError as e:
        sys.exit(f"reference_bench.py: {e} (install with scripts/install-deps.sh --with-reference)")
    torch.set_num_threads(a.threads)
    img = cv2.imread(a.image, cv2.IMREAD_GRAYSCALE)
    if img is None:
        sys.exit(f"reference_bench.py: cannot read {a.image}")
    ref = XFeatReference(os.path.join(shared, "weights", "xfeat.pt"))
    times = []
    for i in range(a.warmup + a.frames):
        t0 = time.perf_counter()
        kp, _, _ = ref.detect_and_compute(img)
        t1 = time.perf_counter()
        if i >= a.warmup:
            times.append(1000.0 * (t1 - t0))
    times = np.sort(np.array(times))
    median, p90 = float(np.median(times)), float(times[min(len(times) - 1, int(0.9 * (len(times) - 1) + 0.5))])
    res = {"impl": "pytorch-reference", "torch": torch.__version__, "threads": a.threads, "frames": a.frames,
           "extract_ms_median": round(median, 3), "extract_ms_p90": round(p90, 3), "keypoints": int(len(kp))}
    if a.json:
        print(json.dumps(res))
    else:
        print(f"reference (PyTorch {torch.__version__}, {a.threads} thread): median {median:.2f} ms, "
              f"p90 {p90:.2f} ms over {a.frames} frames, {len(kp)} keypoints")


if __name__ == "__main__":
    main()
