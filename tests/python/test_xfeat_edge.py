#!/usr/bin/env python3
"""The xfeat_edge module on the build tree: extraction of a golden frame equals `xfeat extract`'s
(the same C++ code, so bit for bit), matching and tracking give sane results.

Environment (set by ctest): PYTHONPATH=<build>/python, XFEAT_CLI=<build>/bin/xfeat,
XFEAT_SHARED=../shared. With CI set, missing shared data is a failure, not a skip."""
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import xfeat_edge

SHARED = os.environ.get("XFEAT_SHARED", "")
GOLDEN = os.path.join(SHARED, "golden")


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:  # P5, width, height, maxval; comments start with #
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos)
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    assert fields[0] == b"P5" and fields[3] == b"255", path
    w, h = int(fields[1]), int(fields[2])
    return np.frombuffer(data[pos + 1:pos + 1 + w * h], dtype=np.uint8).reshape(h, w)


def golden(name):
    path = os.path.join(GOLDEN, name + ".pgm")
    if not os.path.exists(path):
        if os.environ.get("CI") in ("true", "1"):
            raise AssertionError(f"shared data missing: {path} (XFEAT_SHARED={SHARED!r})")
        raise unittest.SkipTest(f"no {path}")
    return path


class ExtractorTest(unittest.TestCase):
    def test_golden_frame_equals_the_cli(self):
        path = golden("tum_00")
        features = xfeat_edge.Extractor().extract(read_pgm(path))
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([os.environ["XFEAT_CLI"], "extract", path, "--out", out], check=True,
                           stdout=subprocess.DEVNULL)
            for name in ("keypoints", "scores", "descriptors"):
                expected = np.load(os.path.join(out, name + ".npy"))
                got = getattr(features, name)
                self.assertEqual(got.dtype, np.float32, name)
                self.assertEqual(got.shape, expected.shape, name)
                self.assertTrue(np.array_equal(got, expected), name)
        self.assertEqual(features.keypoints.shape[1], 2)
        self.assertEqual(features.descriptors.shape[1], 64)
        self.assertGreater(len(features), 1000)

    def test_rejects_a_colour_array(self):
        with self.assertRaises(ValueError):
            xfeat_edge.Extractor().extract(np.zeros((360, 480, 3), np.uint8))


class MatchAndTrackTest(unittest.TestCase):
    def test_a_pair_matches_and_tracks(self):
        extractor = xfeat_edge.Extractor()
        f0 = extractor.extract(read_pgm(golden("tum_00")))
        f1 = extractor.extract(read_pgm(golden("tum_05")))
        matches = xfeat_edge.match(f0, f1)
        self.assertEqual(matches.dtype, np.int32)
        self.assertGreater(len(matches), 500)
        self.assertTrue((matches[:, 0] < len(f0)).all() and (matches[:, 1] < len(f1)).all())

        tracker = xfeat_edge.Tracker()
        self.assertEqual(len(tracker.update(f0)["ids"]), 0)  # nothing to match the first frame to
        tracks = tracker.update(f1)
        self.assertEqual(len(tracks["ids"]), len(matches))  # every mutual match continues a track
        self.assertEqual(tracks["xy"].shape, (len(matches), 2))


if __name__ == "__main__":
    unittest.main(verbosity=2)
