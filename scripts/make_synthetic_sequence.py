#!/usr/bin/env python3
"""Renders a synthetic grey image sequence for `xfeat track` (no dataset material involved).

A procedural scene (smooth shading, random blobs, line segments and checker patches, all from a
fixed seed) is viewed through a smooth sequence of small homographies: a pan along a slow
Lissajous path plus a slight rotation and zoom. The motion is periodic, so any number of frames
stays inside the scene and neighbouring frames always overlap by far more than the tracker needs.

    python3 scripts/make_synthetic_sequence.py OUT_DIR [--frames 24] [--size 640x480] [--seed 7]

writes OUT_DIR/frame_0000.pgm ... as binary 8-bit PGM (P5). Needs only numpy (no OpenCV), so it
runs in CI and on a board. The output is ours to publish (docs/track_example.png comes from it).
"""

import argparse
import math
import os
import sys

import numpy as np

# The scene is this much larger than a frame, so the pan, rotation and zoom below never look
# past its border (worst case: 45 px pan + 4 degrees + 6% zoom-out on a 640x480 frame).
SCENE_SCALE = 1.5
# Motion per frame stays a few pixels: a tracker matching frame to frame sees real but easy
# displacements. Periods are in frames; amplitudes in pixels / degrees / relative scale.
PAN_X_PX, PAN_X_PERIOD = 45.0, 120.0
PAN_Y_PX, PAN_Y_PERIOD = 25.0, 170.0
ROT_DEG, ROT_PERIOD = 4.0, 150.0
ZOOM, ZOOM_PERIOD = 0.06, 200.0
SENSOR_NOISE_SIGMA = 1.5  # grey levels, fresh per frame, so frames are not bit-identical crops


def smooth_noise(rng, h, w, cells):
    """Low-frequency shading: a coarse random grid upsampled bilinearly."""
    gh, gw = cells + 1, int(cells * w / h) + 1
    grid = rng.uniform(-1.0, 1.0, (gh, gw))
    ys = np.linspace(0, gh - 1, h)
    xs = np.linspace(0, gw - 1, w)
    y0 = np.clip(ys.astype(int), 0, gh - 2)
    x0 = np.clip(xs.astype(int), 0, gw - 2)
    fy = (ys - y0)[:, None]
    fx = (xs - x0)[None, :]
    a = grid[y0][:, x0]
    b = grid[y0][:, x0 + 1]
    c = grid[y0 + 1][:, x0]
    d = grid[y0 + 1][:, x0 + 1]
    return (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy


def window(h, w, cx, cy, radius):
    """Clipped integer bounds of a square window around (cx, cy), or None when outside."""
    x0, x1 = max(0, int(cx - radius)), min(w, int(cx + radius) + 1)
    y0, y1 = max(0, int(cy - radius)), min(h, int(cy + radius) + 1)
    if x0 >= x1 or y0 >= y1:
        return None
    return y0, y1, x0, x1


def render_scene(h, w, seed):
    rng = np.random.default_rng(seed)
    img = 120.0 + 35.0 * smooth_noise(rng, h, w, 6) + 12.0 * smooth_noise(rng, h, w, 24)
    area = h * w / (640.0 * 480.0)

    # Blobs: Gaussian spots of both polarities, small ones (corner-like) and wide ones (shading).
    for _ in range(int(260 * area)):
        cx, cy = rng.uniform(0, w), rng.uniform(0, h)
        sigma = rng.choice([rng.uniform(2.0, 6.0), rng.uniform(6.0, 22.0)])
        amp = rng.uniform(40.0, 90.0) * rng.choice([-1.0, 1.0])
        win = window(h, w, cx, cy, 3 * sigma)
        if win is None:
            continue
        y0, y1, x0, x1 = win
        yy, xx = np.mgrid[y0:y1, x0:x1]
        img[y0:y1, x0:x1] += amp * np.exp(-((xx - cx) ** 2 + (yy - cy) ** 2) / (2 * sigma * sigma))

    # Line segments with soft edges (distance to the segment through a smooth step).
    for _ in range(int(90 * area)):
        ax, ay = rng.uniform(0, w), rng.uniform(0, h)
        length, angle = rng.uniform(30.0, 180.0), rng.uniform(0, math.pi)
        bx, by = ax + length * math.cos(angle), ay + length * math.sin(angle)
        half_width = rng.uniform(1.0, 3.5)
        value = rng.choice([rng.uniform(0, 50), rng.uniform(200, 255)])
        y0, y1 = max(0, int(min(ay, by) - 5)), min(h, int(max(ay, by) + 6))
        x0, x1 = max(0, int(min(ax, bx) - 5)), min(w, int(max(ax, bx) + 6))
        if x0 >= x1 or y0 >= y1:
            continue
        yy, xx = np.mgrid[y0:y1, x0:x1].astype(float)
        dx, dy = bx - ax, by - ay
        t = np.clip(((xx - ax) * dx + (yy - ay) * dy) / (dx * dx + dy * dy), 0, 1)
        dist = np.hypot(xx - (ax + t * dx), yy - (ay + t * dy))
        alpha = np.clip(half_width + 0.5 - dist, 0, 1)
        img[y0:y1, x0:x1] = img[y0:y1, x0:x1] * (1 - alpha) + value * alpha

    # Checker patches: strong repeatable corners, in several cell sizes and contrasts.
    for _ in range(int(12 * area)):
        pw, ph = int(rng.uniform(30, 90)), int(rng.uniform(30, 90))
        x0, y0 = int(rng.uniform(0, w - pw)), int(rng.uniform(0, h - ph))
        cell = int(rng.uniform(5, 18))
        lo, hi = rng.uniform(10, 90), rng.uniform(160, 250)
        yy, xx = np.mgrid[0:ph, 0:pw]
        img[y0:y0 + ph, x0:x0 + pw] = np.where(((yy // cell + xx // cell) % 2) == 0, lo, hi)

    return np.clip(img, 0, 255)


def camera_homography(t, fw, fh, sw, sh):
    """3x3 H mapping frame pixels (x, y, 1) of frame t to scene pixels."""
    pan_x = PAN_X_PX * math.sin(2 * math.pi * t / PAN_X_PERIOD)
    pan_y = PAN_Y_PX * math.sin(2 * math.pi * t / PAN_Y_PERIOD)
    theta = math.radians(ROT_DEG) * math.sin(2 * math.pi * t / ROT_PERIOD)
    scale = 1.0 + ZOOM * math.sin(2 * math.pi * t / ZOOM_PERIOD)
    c, s = math.cos(theta) / scale, math.sin(theta) / scale
    # Frame centre -> origin, rotate/zoom, then to the panned point near the scene centre.
    to_origin = np.array([[1, 0, -fw / 2], [0, 1, -fh / 2], [0, 0, 1]], float)
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]], float)
    to_scene = np.array([[1, 0, sw / 2 + pan_x], [0, 1, sh / 2 + pan_y], [0, 0, 1]], float)
    return to_scene @ rot @ to_origin


def warp(scene, H, fw, fh):
    """Samples the scene at H * (frame pixel), bilinearly."""
    sh, sw = scene.shape
    ys, xs = np.mgrid[0:fh, 0:fw].astype(float)
    pts = H @ np.stack([xs.ravel(), ys.ravel(), np.ones(fw * fh)])
    x = np.clip(pts[0] / pts[2], 0, sw - 1.001)
    y = np.clip(pts[1] / pts[2], 0, sh - 1.001)
    x0, y0 = x.astype(int), y.astype(int)
    fx, fy = x - x0, y - y0
    v = (scene[y0, x0] * (1 - fx) * (1 - fy) + scene[y0, x0 + 1] * fx * (1 - fy) +
         scene[y0 + 1, x0] * (1 - fx) * fy + scene[y0 + 1, x0 + 1] * fx * fy)
    return v.reshape(fh, fw)


def write_pgm(path, img):
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (img.shape[1], img.shape[0]))
        f.write(img.astype(np.uint8).tobytes())
    os.replace(tmp, path)


def parse_size(text):
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must be WxH, got '{text}'")
    if w < 64 or h < 64:
        raise argparse.ArgumentTypeError(f"size must be at least 64x64, got '{text}'")
    return w, h


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out_dir", help="directory for frame_NNNN.pgm (created if missing)")
    ap.add_argument("--frames", type=int, default=24, help="number of frames (default 24)")
    ap.add_argument("--size", type=parse_size, default=(640, 480), help="frame size WxH (default 640x480)")
    ap.add_argument("--seed", type=int, default=7, help="scene seed (default 7)")
    args = ap.parse_args(argv)
    if args.frames < 1:
        ap.error("--frames must be at least 1")

    fw, fh = args.size
    sw, sh = int(fw * SCENE_SCALE), int(fh * SCENE_SCALE)
    scene = render_scene(sh, sw, args.seed)
    noise = np.random.default_rng(args.seed + 1)
    os.makedirs(args.out_dir, exist_ok=True)
    digits = max(4, len(str(args.frames - 1)))
    for t in range(args.frames):
        frame = warp(scene, camera_homography(t, fw, fh, sw, sh), fw, fh)
        frame += noise.normal(0.0, SENSOR_NOISE_SIGMA, frame.shape)
        write_pgm(os.path.join(args.out_dir, f"frame_{t:0{digits}d}.pgm"), np.clip(np.rint(frame), 0, 255))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
