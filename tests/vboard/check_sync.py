#!/usr/bin/python3
"""Checks a virtual-board run's sound (tests/vboard): lip sync against what the card played, and
the card going away and coming back mid-speech.

    check_sync.py RESULTS_DIR

talkface played into snd-aloop's card; loop-rec recorded its other end (loop.raw, 16-bit mono at
16 kHz, and loop-times.txt: CLOCK_MONOTONIC ns and the position in loop.raw of the sample being
captured then). frames.tsv has, per frame, its predicted flip (t_s), the track time it was drawn
for (track_s) and the last completed flip (last_flip_s). sync-ref.wav is the sync text's voice as
`talkface track --audio` makes it: its samples are found in the recording, which fixes where the
utterance's sample 0 lies; the sound heard at a frame's predicted flip is then its position in
the utterance, and the frame's offset is track_s minus that (positive: the mouth is ahead).
Offset and jitter are printed; the median offset must be within +-40 ms, and so must two frames
in three. Not every frame: the sync text counts ("one two three ..."), and a window cut by an
underrun (many under TCG) can match a like-sounding word a few hundred ms away with a good score,
which says nothing about the kiosk's clock; the worst frame is printed. How late the real flips
came against the prediction is printed (information: large under TCG).

Device loss (init.sh unbinds snd_aloop.0 mid-speech and binds it again): talkface said once that
the card went away and once that it is back; the lips went on on the frame clock (track_s grew
with t_s) and the kiosk kept speaking; the recording holds sound again after the card came back
(the next utterance played on it). Standard library only.
"""
import bisect
import statistics
import sys
import wave
from array import array
from pathlib import Path

from checklist import Checklist

RATE = 16000
LIMIT_S = 0.040


def marks_of(res):
    marks = {}
    for line in (res / "events.txt").read_text().splitlines():
        t, _, what = line.partition(" ")
        marks.setdefault(what, float(t))
    return marks


def frames_of(res):
    """(index, t_s, mode, spoken, track_s or None, last_flip_s or None), from frames.tsv."""
    out = []
    lines = (res / "frames" / "frames.tsv").read_text(errors="replace").splitlines()
    head = lines[0].split("\t")
    col = {name: i for i, name in enumerate(head)}
    if "track_s" not in col:
        raise SystemExit("vboard check: FAIL frames.tsv has no track_s column (talkface too old?)")
    for line in lines[1:]:
        c = line.split("\t")
        num = lambda v: None if v == "-" else float(v)
        out.append((int(c[0]), float(c[1]), c[2], c[col["spoken"]], num(c[col["track_s"]]), num(c[col["last_flip_s"]])))
    return out


class Recording:
    """loop.raw and its times: which sample was being captured at a given CLOCK_MONOTONIC time."""

    def __init__(self, res):
        self.samples = array("h")
        self.samples.frombytes((res / "loop.raw").read_bytes())
        self.times, self.index, self.notes = [], [], []
        for line in (res / "loop-times.txt").read_text().splitlines():
            p = line.split()
            if p[0] == "#":
                self.notes.append((p[1], int(p[2]) * 1e-9))
            else:
                self.times.append(int(p[0]) * 1e-9)
                self.index.append(int(p[1]))

    def at(self, t):
        """Position (samples, fractional) captured at time t: the nearest reading, on at the rate."""
        i = bisect.bisect_left(self.times, t)
        if i == len(self.times) or (i > 0 and t - self.times[i - 1] < self.times[i] - t):
            i -= 1
        return self.index[i] + (t - self.times[i]) * RATE



def envelope(x, start, end, step=32):
    """Mean absolute value of x[start:end] in windows of `step` samples (2 ms at 16 kHz)."""
    return [sum(abs(v) for v in x[i:i + step]) / step for i in range(max(0, start), min(len(x), end) - step + 1, step)]


def ncc(a, b):
    num = sum(p * q for p, q in zip(a, b))
    den = (sum(p * p for p in a) * sum(q * q for q in b)) ** 0.5
    return num / den if den else 0.0


def heard_position(rec, k, ref, ref_env, guess, step=32, window_s=0.25, search_s=0.5):
    """Where in ref the sound ending at recording sample k is: the last `window_s` of the
    recording matched against ref's envelope around `guess` (s), then sample by sample.
    (position in s, match quality 0..1), or None when the recording is (nearly) silent there.
    Local, so a gap in the recording (the card ran dry and caught up) does not shift it."""
    n = int(window_s * RATE) // step * step
    win = envelope(rec.samples, k - n, k, step)
    # A window mostly of silence (the sound's onset, or a gap where the card ran dry) matches
    # anywhere: it is left out rather than guessed.
    if len(win) < n // step or sum(v > 100 for v in win) < 0.8 * len(win):
        return None
    lo = max(0, int((guess - search_s) * RATE) // step - len(win))
    hi = min(len(ref_env) - len(win), int((guess + search_s) * RATE) // step)
    if hi <= lo:
        return None
    best = max(range(lo, hi), key=lambda j: ncc(win, ref_env[j:j + len(win)]))
    # Refine to the sample on the waveform itself, +-step around the envelope's match.
    wav = rec.samples[k - n:k]
    start = best * step
    fine = max(range(max(0, start - step), min(len(ref) - n, start + step) + 1),
               key=lambda j: sum(wav[i] * ref[j + i] for i in range(0, n, 4)))
    return (fine + n) / RATE, ncc(win, ref_env[best:best + len(win)])


def pct(xs, p):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(p * (len(xs) - 1) + 0.5))]


def main():
    res = Path(sys.argv[1])
    check = Checklist()
    marks, frames = marks_of(res), frames_of(res)
    log = (res / "talkface.log").read_text(errors="replace")
    rec = Recording(res)
    print(f"vboard: sound: {len(rec.samples) / RATE:.1f} s recorded, {len(rec.times)} readings, "
          f"{sum(w == 'xrun' for w, _ in rec.notes)} overruns; "
          + "; ".join(line for line in log.splitlines() if line.startswith("audio: ") and "period" in line)[:200])

    # --- lip sync ----------------------------------------------------------------------------
    text = (res / "sync-text").read_text().strip()
    with wave.open(str(res / "sync-ref.wav")) as w:
        ref = array("h")
        ref.frombytes(w.readframes(w.getnframes()))
        check(w.getframerate() == RATE and w.getnchannels() == 1, f"the voice is {RATE} Hz mono ({w.getframerate()} Hz)")
    ref_env = envelope(ref, 0, len(ref))
    dur = len(ref) / RATE
    seg = [f for f in frames if marks["type sync"] <= f[1] <= marks["idle-after-sync"] and f[2] == "speaking"
           and f[3] == text and f[4] is not None]
    offsets, silent, poor = [], 0, 0
    for _, t, _, _, track, _ in seg:
        if not 0.3 <= track <= dur:  # the first 0.3 s: not enough sound before it to match
            continue
        found = heard_position(rec, int(rec.at(t)), ref, ref_env, track)
        if found is None:
            silent += 1
        elif found[1] < 0.9:
            poor += 1
        else:
            offsets.append(track - found[0])
    print(f"vboard: sync offsets (ms, mouth ahead of the sound is +; {silent} frames at silence, {poor} matched "
          f"poorly, left out): " + " ".join(f"{o * 1000:+.1f}" for o in offsets))
    # Under TCG about a frame a second: the 4.7 s text gives 4-8 speaking frames, 2-3 past its
    # first 0.3 s with sound to match.
    check(len(offsets) >= 2, f"{len(offsets)} frames of the sync text matched against its sound (of {len(seg)} speaking)")
    if offsets:
        mean = statistics.fmean(offsets)
        jitter = statistics.pstdev(offsets)
        worst = max(offsets, key=abs)
        print(f"vboard: lip sync: offset {mean * 1000:+.1f} ms mean, jitter {jitter * 1000:.1f} ms (sd), "
              f"worst {worst * 1000:+.1f} ms over {len(offsets)} frames")
        median = statistics.median(offsets)
        within = sum(abs(o) <= LIMIT_S for o in offsets)
        check(abs(median) <= LIMIT_S, f"the median offset within +-{LIMIT_S * 1000:.0f} ms of the sound ({median * 1000:+.1f} ms)")
        check(3 * within >= 2 * len(offsets),
              f"two frames in three within +-{LIMIT_S * 1000:.0f} ms ({within} of {len(offsets)}; worst {worst * 1000:+.1f} ms)")

    # --- flips: how late the real flip came against the prediction (frame i's flip is frame
    # i+1's last_flip_s; consecutive frames only).
    late = [b[5] - a[1] for a, b in zip(frames, frames[1:]) if b[0] == a[0] + 1 and b[5] is not None]
    if late:
        print(f"vboard: flips against the prediction ({len(late)} frames): median {pct(late, 0.5) * 1000:.0f} ms late, "
              f"90th percentile {pct(late, 0.9) * 1000:.0f} ms, worst {max(late) * 1000:.0f} ms "
              f"(information: TCG draws slowly; a viewer sees this on top of the offset)")

    # --- the card went away and came back -----------------------------------------------------
    # The unbind is the one "No such device"; a write that timed out (EIO: the loaded TCG guest
    # ran the loopback's timer too late for the 50 ms buffer) is a loss too, reported apart.
    lines = log.splitlines()
    away = [line for line in lines if "went away (No such device)" in line]
    other = [line for line in lines if "went away" in line and line not in away]
    back = [i for i, line in enumerate(lines) if line.startswith("audio: ") and line.endswith(" is back")]
    check(len(away) == 1, f"one line said the card went away when it was unbound ({len(away)})")
    check(bool(away) and any(i > lines.index(away[0]) for i in back), "talkface said the card is back after it")
    if other:
        print(f"vboard info: {len(other)} other losses of the card (not the unbind): {other[0]}")
    lost = [f for f in frames if marks["unbind"] + 0.5 <= f[1] <= marks["card-back"] and f[4] is not None]
    check(len(lost) >= 2 and all(f[2] == "speaking" for f in lost),
          f"the kiosk went on speaking without the card ({len(lost)} frames from the unbind to its return)")
    if len(lost) >= 2:
        # On the frame clock: the track time grows by the frames' time, or less where it waits
        # for the voice to make the next chunk (the lips hold at the end of what is made).
        steps = [(b[4] - a[4], b[1] - a[1]) for a, b in zip(lost, lost[1:])]
        ahead = max(dt_track - dt for dt_track, dt in steps)
        grew = sum(dt_track for dt_track, _ in steps)
        check(ahead < 0.002 and grew > 0.5, f"without the card the lips went on on the frame clock ({grew:.2f} s "
              f"of track over {sum(dt for _, dt in steps):.2f} s of frames, never ahead of it: {ahead * 1000:+.2f} ms)")
    opens = [t for w, t in rec.notes if w == "open"]
    reopened = [t for t in opens if t > marks["rebind"]]
    check(len(reopened) >= 1, f"loop-rec recorded the card again after the bind ({len(opens)} opens)")
    if reopened and "type long" in marks:
        k = int(rec.at(marks["type long"]))
        loud = max((abs(s) for s in rec.samples[k:]), default=0)
        check(loud > 1000, f"the next utterance played on the card after it came back (peak {loud} after the long text was typed)")
    summary = next((line for line in log.splitlines() if line.startswith("run: audio:")), "")
    check("times without the device" in summary and " 0 times without" not in summary, f"the run summary counts the loss: {summary}")

    print(f"vboard: sound {'PASS' if not check.fails else 'FAIL'} ({len(check.fails)} failed checks)")
    return 0 if not check.fails else 1


if __name__ == "__main__":
    sys.exit(main())
