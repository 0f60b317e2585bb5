"""The timeline of one utterance in the loopback recording (tests/vboard, check_sync.py): which
sample of the utterance the card was playing at each recorded sample.

What snd-aloop's capture end records of an utterance is its samples in order, interrupted where
the playback ran dry (an underrun): the card then records exact zeros (the stream stopped), or,
when the guest stalled past the end of what was written, the ring buffer's stale contents again:
exact copies of sound recorded before (one buffer earlier, or, for slots a loaded guest had not
written again, up to 0.3 s earlier; 250 ms of it at a time seen under TCG). Neither is the
utterance going on: its position holds there. Every other recorded sample is the utterance's
next one, since talkface writes every sample once (after a recovery it writes the block that
failed again, nothing is skipped). So the utterance position heard at recording sample k is the
number of genuine samples before k, plus one constant. Waveform anchors fix that constant: 20 ms
blocks of loud genuine sound found sample by sample in the reference (the voice's samples,
`talkface track --audio`: the kiosk's samples match them at a normalised correlation of
0.95-1.0 where the count puts them). Anchors whose constant is more than 2 ms from the median are
off the timeline (a stale block played late, not an exact copy of anything recorded) and left
out; a stretch lost or played twice unseen would split them. Each position is read against its
nearest anchor on the timeline.

This replaces matching each frame's window of sound on its own: a window holding a gap or a
stale replay matched other words of the text (+489 ms and +36.8 ms in a saved x86_64 run whose
timeline puts both frames within 1 ms of their sound). Standard library only.
"""
import bisect
import statistics

RATE = 16000
BLOCK = 320  # an anchor: 20 ms
LOUD = 500  # mean |sample| of an anchor block: voiced speech (the quietest fricatives are ~20)
GOOD = 0.95  # an anchor's normalised correlation with the reference at its place


def _runs(flags, lo, hi):
    """(start, end) of each run of true flags[i] for i in [lo, hi)."""
    out, i = [], lo
    while i < hi:
        if flags(i):
            j = i
            while j < hi and flags(j):
                j += 1
            out.append((i, j))
            i = j
        else:
            i += 1
    return out


def _ncc(x, a, ref, b, n):
    num = ea = eb = 0
    for i in range(n):
        p, q = x[a + i], ref[b + i]
        num += p * q
        ea += p * p
        eb += q * q
    den = (ea * eb) ** 0.5
    return num / den if den else 0.0


class Timeline:
    """The utterance `ref` (samples) in recording `x` between samples lo and hi."""

    def __init__(self, x, lo, hi, ref, min_zeros=16, min_replay=32, history=2 * RATE):
        self.lo, self.hi, self.ref_len = lo, hi, len(ref)
        keep = bytearray(b"\1") * (hi - lo)
        # A stale replay is the ring's contents played again: an exact copy of sound recorded
        # before (the ring's slots keep what was written until the next write reaches them,
        # under a loaded TCG up to 0.3 s earlier). Every 16-sample window is looked up among
        # those recorded from `history` before lo on; a run of copies of min_replay or more that
        # is not silence is a replay.
        zeros = [r for r in _runs(lambda i: x[i] == 0, lo, hi) if r[1] - r[0] >= min_zeros]
        seen = {}
        for i in range(max(0, lo - history), hi - 16):
            seen.setdefault(tuple(x[i:i + 16]), i)
        copy = bytearray(hi - lo)
        for i in range(lo, hi - 16):
            w = tuple(x[i:i + 16])
            if seen.get(w, i) < i and max(w) - min(w) > 8:
                copy[i - lo:i - lo + 16] = b"\1" * 16
        replays = [(lo + a, lo + b) for a, b in _runs(lambda j: copy[j], 0, hi - lo) if b - a >= min_replay]
        for a, b in zeros + replays:
            keep[a - lo:b - lo] = bytes(b - a)
        # cum[i]: genuine samples in [lo, lo + i)
        self.cum = [0] * (hi - lo + 1)
        c = 0
        for i, k in enumerate(keep):
            self.cum[i] = c
            c += k
        self.cum[hi - lo] = c
        self.genuine = c
        self.keep = keep
        # Gaps of the utterance (after its first genuine sample, before its last): where and how long.
        first = keep.find(1)
        last = keep.rfind(1)
        self.first = lo + first if first >= 0 else hi
        self.gaps = []
        for a, b in sorted(zeros + replays):
            if self.first < a and b <= lo + last:
                self.gaps.append((a, b, "zeros" if (a, b) in zeros else "replay"))
        self.anchors = self._anchor(x, ref)

    def count(self, k):
        """Genuine samples recorded before recording sample k."""
        return self.cum[min(max(k - self.lo, 0), self.hi - self.lo)]

    def _anchor(self, x, ref):
        """(genuine count, count - reference position, correlation) of each anchor found."""
        anchors = []
        diff = None  # count - reference position at the last anchor
        i = self.first - self.lo
        n = self.hi - self.lo
        while i + BLOCK <= n:
            a = self.lo + i
            if self.cum[i + BLOCK] - self.cum[i] != BLOCK or sum(abs(v) for v in x[a:a + BLOCK]) < LOUD * BLOCK:
                i += BLOCK // 2
                continue
            c = self.cum[i]
            # The first anchor: anywhere the count allows (it starts at the utterance's first
            # sample, give or take the voice's leading silence); then near the last one.
            spans = [24, 800] if diff is not None else [RATE // 4]
            best = None
            for span in spans:
                centre = c - (diff if diff is not None else 0)
                lo_, hi_ = max(0, centre - span), min(len(ref) - BLOCK, centre + span)
                for r in range(lo_, hi_ + 1):
                    s = _ncc(x, a, ref, r, BLOCK)
                    if best is None or s > best[0]:
                        best = (s, r)
                if best and best[0] >= GOOD:
                    break
            if best and best[0] >= GOOD:
                diff = c - best[1]
                anchors.append((c, diff, best[0]))
            i += BLOCK
        return anchors

    def position(self, k):
        """(utterance position in samples heard at recording sample k, its anchor's correlation,
        genuine samples between k and that anchor), or None without an anchor. Negative: before
        the utterance's first sample was heard. Read against the nearest anchor on the timeline."""
        on = self.on_timeline()
        if not on:
            return None
        c = self.count(k)
        keys = [a[0] for a in on]
        j = bisect.bisect_left(keys, c)
        near = min((a for a in on[max(0, j - 1):j + 1]), key=lambda a: abs(a[0] - c))
        return c - near[1], near[2], abs(near[0] - c)

    def constant(self):
        """The median anchor constant (genuine count minus reference position), samples."""
        return statistics.median(a[1] for a in self.anchors) if self.anchors else 0

    def on_timeline(self, tolerance=32):
        """The anchors whose constant is within `tolerance` samples (2 ms) of the median. All of
        them when every genuine sample is the utterance's next; a stretch lost or played twice
        unseen splits them in two; a stale block played late (its slot not yet overwritten, so no
        exact copy of what was recorded before) is one anchor off."""
        c = self.constant()
        return [a for a in self.anchors if abs(a[1] - c) <= tolerance]
