#!/usr/bin/python3
"""Tests of sync_timeline.Timeline on a recording made by hand the way snd-aloop records an
utterance with underruns: the utterance's samples in order, cut by exact zeros (the stream
stopped) and by stale replays of the ring buffer (copies of the samples one buffer earlier).
Run by CTest (vboard_sync_timeline), not a board: seconds, standard library only."""
import math
import random
import sys
import unittest
from array import array
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sync_timeline import RATE, Timeline  # noqa: E402

BUF = 800


def voice(seconds, seed=7):
    """Voice-like samples: voiced stretches (a 120-180 Hz buzz with harmonics, its envelope
    moving) between quiet breaths of noise, like the counting text's words and pauses."""
    rnd = random.Random(seed)
    out = array("h")
    t = 0
    while len(out) < seconds * RATE:
        word = int(rnd.uniform(0.25, 0.4) * RATE)
        f0 = rnd.uniform(120, 180)
        for i in range(word):
            env = math.sin(math.pi * i / word)
            s = sum(math.sin(2 * math.pi * f0 * h * (t + i) / RATE) / h for h in range(1, 6))
            out.append(int(6000 * env * s + rnd.gauss(0, 30)))
        t += word
        for _ in range(int(rnd.uniform(0.05, 0.15) * RATE)):
            out.append(int(rnd.gauss(0, 15)))
            t += 1
    return out


class TimelineTest(unittest.TestCase):
    def setUp(self):
        self.ref = voice(3.0)

    def record(self, cuts, lose=None, lag=BUF):
        """The recording: 0.3 s of zeros, then ref with, at each utterance position p of `cuts`,
        a stale replay of `replay` samples (copies of those recorded `lag` before) and `zeros`
        zeros: [(p, replay, zeros)]. `lose`:
        (p, n) drops n utterance samples at p unseen. Returns (recording, {rec index: utterance
        position} at checkpoints, where replays and zeros hold the position)."""
        rec = array("h", bytes(2 * int(0.3 * RATE)))
        truth = {}
        p = 0
        for at, replay, zeros in sorted(cuts) + [(len(self.ref), 0, 0)]:
            while p < at:
                if lose and p == lose[0]:
                    p += lose[1]
                    continue
                if p % 97 == 0:
                    truth[len(rec)] = p
                rec.append(self.ref[p])
                p += 1
            for _ in range(replay):
                truth.setdefault(len(rec), p)
                rec.append(rec[len(rec) - lag])
            for _ in range(zeros):
                truth.setdefault(len(rec), p)
                rec.append(0)
        rec.extend(bytes(2 * int(0.3 * RATE)))
        return rec, truth

    def test_positions_through_zeros_and_stale_replays(self):
        cuts = [(4000, 200, 200), (12345, 3200, 4000), (20011, 800, 0), (31000, 0, 1600)]
        rec, truth = self.record(cuts)
        tl = Timeline(rec, 0, len(rec), self.ref)
        self.assertEqual(len(tl.on_timeline()), len(tl.anchors))
        self.assertGreater(len(tl.anchors), 40)
        kinds = sorted((b - a, kind) for a, b, kind in tl.gaps)
        self.assertEqual(kinds, sorted([(200, "replay"), (200, "zeros"), (3200, "replay"), (4000, "zeros"),
                                        (800, "replay"), (1600, "zeros")]))
        for k, p in truth.items():
            self.assertEqual(tl.position(k)[0], p, f"recording sample {k}")

    def test_stale_sound_from_further_back(self):
        # A loaded guest replays ring slots not written for a while: copies from 0.3 s back.
        rec, truth = self.record([(9000, 400, 300), (30000, 1200, 0)], lag=int(0.3 * RATE))
        tl = Timeline(rec, 0, len(rec), self.ref)
        self.assertEqual(sorted(b - a for a, b, kind in tl.gaps if kind == "replay"), [400, 1200])
        for k, p in truth.items():
            self.assertEqual(tl.position(k)[0], p, f"recording sample {k}")

    def test_before_the_sound_is_before_sample_zero(self):
        rec, _ = self.record([])
        tl = Timeline(rec, 0, len(rec), self.ref)
        self.assertLessEqual(tl.position(100)[0], 0)
        self.assertEqual(tl.position(len(rec) - 10)[0], len(self.ref))

    def test_sound_lost_unseen_splits_the_anchors(self):
        rec, _ = self.record([(9000, 400, 400)], lose=(20000, 640))
        tl = Timeline(rec, 0, len(rec), self.ref)
        constants = sorted({a[1] for a in tl.anchors})
        self.assertEqual(constants[-1] - constants[0], 640)  # an anchor across the cut may fall between
        self.assertLess(len(tl.on_timeline()), 0.9 * len(tl.anchors))

    def test_no_anchor_in_silence(self):
        rec = array("h", bytes(2 * RATE))
        tl = Timeline(rec, 0, len(rec), self.ref)
        self.assertEqual(tl.anchors, [])
        self.assertIsNone(tl.position(100))


if __name__ == "__main__":
    unittest.main()
