#!/usr/bin/python3
"""Checks a virtual-board run's sound (tests/vboard): lip sync against what the card played, and
the card going away and coming back mid-speech.

    check_sync.py RESULTS_DIR

talkface played into snd-aloop's card; loop-rec recorded its other end (loop.raw, 16-bit mono at
16 kHz, and loop-times.txt: CLOCK_MONOTONIC ns and the position in loop.raw of the sample being
captured then). frames.tsv has, per frame, its predicted flip (t_s), the track time it was drawn
for (track_s) and the last completed flip (last_flip_s). sync-ref.wav is the sync text's voice as
`talkface track --audio` makes it. sync_timeline.py finds the utterance in the recording: its
samples in order, cut by underruns (exact zeros, or stale replays of the card's ring buffer),
which hold its position; waveform anchors fix where its sample 0 lies. The sound heard at a
frame's predicted flip is then the utterance position at that recording sample, and the
frame's offset is track_s minus it (positive: the mouth is ahead). Every speaking frame of the
sync text is judged: those drawn while it sounded must each be within +-20 ms (the issue's
goal), those before its first sample must show the lips waiting (at most 20 ms into the track);
nine anchors in ten must agree within 2 ms (one timeline). How late the real flips came against the prediction is printed (information: large
under TCG; a viewer sees it on top of the offset).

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
from sync_timeline import GOOD, Timeline

RATE = 16000
GOAL_S = 0.020  # the goal: the mouth within +-20 ms of the sound it makes
ON_TIMELINE = 0.9
MIN_FRAMES = 2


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
    dur = len(ref) / RATE
    timeline = Timeline(rec.samples, int(rec.at(marks["type sync"])), int(rec.at(marks["idle-after-sync"])), ref)
    gaps = timeline.gaps
    print(f"vboard: the sync text in the recording: {timeline.genuine / RATE:.3f} s of its sound (the voice's: "
          f"{dur:.3f} s), {len(timeline.anchors)} anchors, {len(gaps)} gaps: "
          f"{sum(b - a for a, b, k in gaps if k == 'zeros') / RATE * 1000:.0f} ms of zeros, "
          f"{sum(b - a for a, b, k in gaps if k == 'replay') / RATE * 1000:.0f} ms of stale replay")
    check(len(timeline.anchors) >= 20, f"the sync text's sound found in the recording ({len(timeline.anchors)} anchors "
          f"of 20 ms matched at >= {GOOD})")
    # Every anchor gives the same constant when no sound was lost or played twice unseen; a
    # stale block played late is one anchor off, a lost stretch splits them.
    on = timeline.on_timeline()
    check(len(on) >= ON_TIMELINE * len(timeline.anchors),
          f"one timeline for the whole utterance ({len(on)} of {len(timeline.anchors)} anchors within 2 ms of "
          f"their median; {ON_TIMELINE:.0%} asked)")
    seg = [f for f in frames if marks["type sync"] <= f[1] <= marks["idle-after-sync"] and f[2] == "speaking"
           and f[3] == text and f[4] is not None]
    during, before, after = [], [], []
    for _, t, _, _, track, _ in seg:
        found = timeline.position(int(rec.at(t)))
        if found is None:
            continue
        heard = found[0] / RATE
        if heard <= 0:
            before.append(track)  # the sound not begun: the lips must wait at 0
        elif heard >= dur:
            after.append(track - dur)
        else:
            during.append((track - heard, track, found))
    offsets = [o for o, _, _ in during]
    print(f"vboard: sync offsets during the sound (ms, mouth ahead of the sound is +; every speaking frame of the "
          f"text, on the timeline): " + " ".join(f"{o * 1000:+.1f}" for o in offsets))
    for o, track, (_, score, apart) in during:
        print(f"vboard:   track {track:.3f} s: offset {o * 1000:+.1f} ms (anchor {apart / RATE * 1000:.0f} ms of sound "
              f"away, correlation {score:.3f})")
    if before:
        print(f"vboard: {len(before)} frames before the sound began, track times " + " ".join(f"{b:.3f}" for b in before))
        check(max(before) <= GOAL_S, f"before the sound began the lips waited ({max(before) * 1000:.1f} ms of track at most)")
    if after:
        print(f"vboard: {len(after)} frames after the sound ended, track minus its end (ms) "
              + " ".join(f"{a * 1000:+.1f}" for a in after))
    # Under TCG about a frame a second: the 4.7 s text gives 2-9 frames while it sounds.
    check(len(offsets) >= MIN_FRAMES, f"{len(offsets)} frames drawn while the sync text sounded "
          f"(of {len(seg)} speaking; {MIN_FRAMES} asked)")
    if offsets:
        mean = statistics.fmean(offsets)
        jitter = statistics.pstdev(offsets)
        worst = max(offsets, key=abs)
        print(f"vboard: lip sync: offset {mean * 1000:+.1f} ms mean, jitter {jitter * 1000:.1f} ms (sd), "
              f"worst {worst * 1000:+.1f} ms over {len(offsets)} frames")
        check(abs(worst) <= GOAL_S, f"every frame within +-{GOAL_S * 1000:.0f} ms of the sound "
              f"(the issue's goal; worst {worst * 1000:+.1f} ms)")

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
