"""The timeline of one utterance in the loopback recording (tests/vboard, check_sync.py): which
sample of the utterance the card was playing at each recorded sample.

What snd-aloop's capture end records of an utterance is its samples in order, interrupted where
the playback ran dry (an underrun): the card then records exact zeros (the stream stopped), or,
when the guest stalled past the end of what was written, the ring buffer's stale contents again
(exact copies of the samples one buffer earlier, seen for up to 250 ms under TCG; the
buffer is talkface's, 800 frames at 16 kHz). Neither is the utterance going on: its position holds
there. Every other recorded sample is the utterance's next one, since talkface writes every
sample once (after a recovery it writes the block that failed again, nothing is skipped). So
the utterance position heard at recording sample k is the number of genuine samples before k,
plus one constant. That constant is fixed by waveform anchors: 20 ms blocks of loud genuine
sound found sample by sample in the reference (the voice's samples, `talkface track --audio`:
the kiosk's samples match them at a normalised correlation of 0.98-1.0 where the count puts
them). Each position is read against its nearest anchor, so a gap misjudged by a few samples
moves only the positions between it and the next anchor.

This replaces matching each frame's window of sound on its own: a window holding a gap or a
stale replay matched other words of the text (+489 ms and +36.8 ms in a saved x86_64 run whose
timeline puts both frames within 1 ms of their sound). Standard library only.
"""
import bisect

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
    """The utterance `ref` (samples) in recording `x` between samples lo and hi, the card's
    ring buffer `buffer_frames` long."""

    def __init__(self, x, lo, hi, ref, buffer_frames, min_zeros=16, min_replay=32):
        self.lo, self.hi, self.ref_len = lo, hi, len(ref)
        keep = bytearray(b"\1") * (hi - lo)
        zeros = [r for r in _runs(lambda i: x[i] == 0, lo, hi) if r[1] - r[0] >= min_zeros]
        start = max(lo, buffer_frames)
        replays = [r for r in _runs(lambda i: x[i] == x[i - buffer_frames], start, hi)
                   if r[1] - r[0] >= min_replay and any(x[r[0]:r[1]])]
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
        the utterance's first sample was heard."""
        if not self.anchors:
            return None
        c = self.count(k)
        keys = [a[0] for a in self.anchors]
        j = bisect.bisect_left(keys, c)
        near = min((a for a in self.anchors[max(0, j - 1):j + 1]), key=lambda a: abs(a[0] - c))
        return c - near[1], near[2], abs(near[0] - c)

    def spread(self):
        """Largest minus smallest anchor constant (samples): 0 when every genuine sample is the
        utterance's next; a lost or repeated stretch the gaps missed shows as a step."""
        d = [a[1] for a in self.anchors]
        return max(d) - min(d) if d else 0
