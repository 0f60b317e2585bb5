#!/usr/bin/python3
"""Checks a virtual-board run (tests/vboard) on the frames talkface drew on vkms.

    check_frames.py RESULTS_DIR [API]

RESULTS_DIR holds what the guest's /init wrote: frames/frame-NNNNNN.ppm and frames/frames.tsv
(talkface run --dump-frames), events.txt (the script's marks, same clock as the frames),
talkface.log, rc, kms-api (the modesetting API the board asked for; API, when given, must agree).
talkface's start-up line must name that API and no fallback may follow it. The checks are on pixels against the first frames at rest: the caption band
appears while typing, the mouth region changes while speaking and returns to the rest image,
for "hello", for the button's repeat, and for "again" typed after the keyboard was unplugged and
plugged in again; the last frame before the SIGTERM was speaking (the display's restore is
check_kms_state.py's). frames.tsv is used only to find frames by time. Prints one line per check;
exit status 0 when all pass. Writes RESULTS_DIR/look-*.png (the rest frame, the most open
mouth of each utterance, a typing frame) for people to look at. Standard library only.
"""
import struct
import sys
import zlib
from pathlib import Path

from checklist import Checklist


def read_ppm(path):
    """Binary PPM (P6, maxval 255) -> (width, height, 3, rows as bytes)."""
    data = Path(path).read_bytes()
    parts = data.split(maxsplit=4)
    if parts[0] != b"P6" or parts[3] != b"255":
        raise ValueError(f"{path}: not a binary 8-bit PPM")
    w, h = int(parts[1]), int(parts[2])
    pix = parts[4]
    if len(pix) != w * h * 3:
        raise ValueError(f"{path}: {len(pix)} bytes of pixels for {w}x{h}")
    return w, h, 3, [pix[y * w * 3:(y + 1) * w * 3] for y in range(h)]


def write_png(path, frame):
    """The frame as an RGB PNG, for people to look at."""
    raw = b"".join(b"\0" + r for r in frame.rows)

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    Path(path).write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", frame.w, frame.h, 8, 2, 0, 0, 0))
                           + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


class Frame:
    def __init__(self, path):
        self.w, self.h, self.ch, self.rows = read_ppm(path)

    def region(self, x0, y0, x1, y1):
        """Grey values of a region given in fractions of the frame, every other pixel."""
        xs = range(int(x0 * self.w), int(x1 * self.w), 2)
        out = []
        for y in range(int(y0 * self.h), int(y1 * self.h), 2):
            r = self.rows[y]
            out.extend((r[x * self.ch] + 2 * r[x * self.ch + 1] + r[x * self.ch + 2]) >> 2 for x in xs)
        return out


def mean_abs_diff(a, b):
    return sum(abs(p - q) for p, q in zip(a, b)) / max(1, len(a))


def main():
    res = Path(sys.argv[1])
    check = Checklist()
    fails = check.fails

    rc = (res / "rc").read_text().strip() if (res / "rc").exists() else "missing"
    check(rc == "0", f"the guest's test script finished (rc {rc})")
    log = (res / "talkface.log").read_text(errors="replace") if (res / "talkface.log").exists() else ""
    check("kms: /dev/dri/card" in log and "(vkms)" in log, "talkface opened vkms")
    asked = (res / "kms-api").read_text().strip() if (res / "kms-api").exists() else "missing"
    if len(sys.argv) > 2:
        check(asked == sys.argv[2], f"the board ran with --kms-api {sys.argv[2]} (kms-api says {asked})")
    start = next((line for line in log.splitlines() if line.startswith("kms: /dev/dri/card")), "")
    used = "atomic" if ", atomic, CRTC" in start else "legacy" if ", legacy, CRTC" in start else "neither"
    check(used == asked and "using the legacy API" not in log,
          f"talkface drove the display with the {asked} API (its start-up line says {used})")
    check(log.count("hid: keyboard") >= 2 and " removed" in log, "talkface saw the keyboard, its removal and its return")
    check("gpio: button on" in log, "talkface opened the gpio-sim button line")

    marks = []
    for line in (res / "events.txt").read_text().splitlines():
        t, _, what = line.partition(" ")
        marks.append((float(t), what))

    def mark(prefix):
        for t, what in marks:
            if what.startswith(prefix):
                return t
        raise SystemExit(f"vboard check: FAIL no mark '{prefix}' in events.txt")

    frames = []  # (t, index, mode, path)
    tsv = (res / "frames" / "frames.tsv").read_text().splitlines()[1:]
    for line in tsv:
        cols = line.split("\t")
        frames.append((float(cols[1]), int(cols[0]), cols[2], res / "frames" / f"frame-{int(cols[0]):06d}.ppm"))
    check(len(frames) >= 20, f"{len(frames)} frames dumped (at least 20)")
    if len(frames) >= 2:
        span = frames[-1][0] - frames[0][0]
        print(f"vboard: {len(frames)} frames over {span:.1f} s: {len(frames) / max(span, 1e-9):.2f} dumped frames/s")

    cache = {}

    def load(path):
        if path not in cache:
            cache[path] = Frame(path)
        return cache[path]

    def between(t0, t1):
        return [f for f in frames if t0 <= f[0] <= t1]

    # Regions (fractions of the frame). The face is fitted to the height, centred; the caption
    # band runs the full width along the bottom. Mouth: the face's lower middle, above the band.
    # Caption: the bottom band, across the full width.
    mouth = (0.38, 0.55, 0.62, 0.76)
    caption = (0.0, 0.80, 1.0, 1.0)
    rest = [f for f in frames if f[0] <= mark("rest-reference")]
    check(len(rest) >= 2, f"{len(rest)} frames at rest before typing")
    ref = load(rest[-1][3])
    ref_mouth, ref_caption = ref.region(*mouth), ref.region(*caption)
    write_png(res / "look-rest.png", ref)
    noise = mean_abs_diff(load(rest[0][3]).region(*mouth), ref_mouth)
    check(noise < 0.5, f"rest frames agree with each other (mouth region differs by {noise:.2f})")

    def caption_seen(t0, t1, what):
        ds = [mean_abs_diff(load(p).region(*caption), ref_caption) for _, _, _, p in between(t0, t1)]
        best = max(ds, default=0)
        if ds:
            write_png(res / f"look-{what.split(',')[0].replace(' ', '-')}-caption.png", load(between(t0, t1)[ds.index(best)][3]))
        check(best > 3.0, f"{what}: the caption band changed (max mean diff {best:.1f} grey levels)")
        return best

    def mouth_moved_and_rested(t0, t1, t_rest, what, need_moving=1):
        seg = between(t0, t1)
        ds = [mean_abs_diff(load(p).region(*mouth), ref_mouth) for _, _, _, p in seg]
        best = max(ds, default=0)
        if ds:
            write_png(res / f"look-{what.split(':')[0].split(',')[0].replace(' ', '-')}-mouth.png", load(seg[ds.index(best)][3]))
        moving = sum(d > 2.0 for d in ds)
        # Under TCG the board draws about one frame a second, so a one-second "hello" may fall
        # between frames: its movement is reported, the long utterance's is required.
        if need_moving == 0:
            print(f"vboard info: {what}: {moving} of {len(seg)} frames differ from rest in the mouth (max {best:.1f})")
        else:
            check(best > 4.0 and moving >= need_moving, f"{what}: the mouth moved ({moving} of {len(seg)} frames differ from rest, max {best:.1f})")
        after = between(t1, t_rest)
        if not after:
            check(False, f"{what}: no frame after the speech to check the rest")
            return
        last = mean_abs_diff(load(after[-1][3]).region(*mouth), ref_mouth)
        check(last < 1.0, f"{what}: the mouth came back to rest (differs by {last:.2f})")

    def said(t0, t1, text, what):
        # The kiosk's own frame log: what the typed reports became (hid decode, layout, repeat).
        texts = {line.split("\t")[7] for line in tsv if t0 <= float(line.split("\t")[1]) <= t1
                 and line.split("\t")[2] == "speaking"}
        check(texts == {text}, f"{what}: the kiosk said {sorted(texts)}, expected ['{text}']")

    said(mark("type hello"), mark("idle-after-hello"), "hello", "hello")
    said(mark("button-down 0.2"), mark("idle-after-repeat"), "hello", "button: short press repeats")
    said(mark("type again"), mark("idle-after-again"), "how are you today it is good to see you", "again, after the re-plug")
    caption_seen(mark("type hello"), mark("idle-after-hello"), "hello")
    mouth_moved_and_rested(mark("type hello"), mark("idle-after-hello"), mark("button-down 0.2"), "hello", 0)
    mouth_moved_and_rested(mark("button-down 0.2"), mark("idle-after-repeat"), mark("button-down 1.5"),
                           "button: short press repeats", 0)
    caption_seen(mark("type again"), mark("idle-after-again"), "again, after the re-plug")
    mouth_moved_and_rested(mark("type again"), mark("idle-after-again"), mark("end-again"), "again, after the re-plug", 2)

    # Issue 16: the question typed on the keyboard reached the agent on the control socket (a
    # typed event), and its answer, said through the socket, moved the face.
    # Only on the boot that ran the sound and agent steps (init.sh's VBOARD_SOUND, the first).
    if (res / "agent-answer").exists():
        agent = (res / "agent.log").read_text(errors="replace") if (res / "agent.log").exists() else ""
        check('"typed"' in agent and "answered, rc 0" in agent, "the agent got the typed question and its say was taken")
        answer = [f for f in between(mark("type question"), mark("idle-after-answer")) if f[2] == "speaking"
                  and tsv[frames.index(f)].split("\t")[7] == (res / "agent-answer").read_text().strip()]
        check(len(answer) >= 1, f"the agent's answer was said ({len(answer)} frames)")
        if answer:
            mouth_moved_and_rested(answer[0][0], answer[-1][0], mark("type sync"), "the agent's answer", 1)

    # The text typed after the re-plug is not the first text: the caption bands differ.
    def caption_at_typing_end(t0, t1):
        seg = [f for f in between(t0, t1) if f[2] == "speaking"]
        return load(seg[0][3]).region(*caption) if seg else None

    a = caption_at_typing_end(mark("type hello"), mark("idle-after-hello"))
    b = caption_at_typing_end(mark("type again"), mark("idle-after-again"))
    d = mean_abs_diff(a, b) if a and b else 0
    check(d > 1.0, f"the caption of 'again' differs from that of 'hello' ({d:.1f})")

    # The signal came mid-speech: the newest frame before it was speaking (the long text).
    before_signal = [f for f in frames if mark("type long") <= f[0] <= mark("sigterm")]
    last = before_signal[-1][2] if before_signal else "none"
    speaking = sum(f[2] == "speaking" for f in before_signal)
    check(last == "speaking", f"SIGTERM mid-speech: the last frame before the signal was '{last}' "
          f"({speaking} speaking frames after the long text was typed)")

    # systemd's side (notify-sink's log): READY=1 once, after the first frame was on the screen;
    # the watchdog fed from READY=1 to the signal with no gap as long as the interval (systemd
    # would have killed the kiosk); STOPPING=1 after the signal.
    notes = []
    for line in (res / "notify.log").read_text(errors="replace").splitlines() if (res / "notify.log").exists() else []:
        t, _, what = line.partition(" ")
        notes.append((float(t), what))
    interval = float((res / "watchdog-s").read_text()) if (res / "watchdog-s").exists() else 20.0  # init.sh's default
    ready = [t for t, what in notes if what.startswith("READY=1")]
    check(len(ready) == 1, f"talkface said READY=1 once ({len(ready)} times)")
    if ready and frames:
        check(ready[0] >= frames[0][0] - 0.05, f"READY=1 came {ready[0] - frames[0][0]:+.2f} s after the first frame's (predicted) flip")
        fed = [ready[0]] + [t for t, what in notes if what == "WATCHDOG=1" and ready[0] <= t <= mark("sigterm")]
        fed.append(mark("sigterm"))
        gap = max(b - a for a, b in zip(fed, fed[1:]))
        check(gap < interval, f"the watchdog was fed {len(fed) - 2} times from READY=1 to SIGTERM, "
              f"longest gap {gap:.2f} s (interval {interval:.0f} s)")
    stopping = [t for t, what in notes if what == "STOPPING=1"]
    check(len(stopping) == 1 and stopping[0] >= mark("sigterm"), f"talkface said STOPPING=1 after SIGTERM ({len(stopping)} times)")
    statuses = [what for t, what in notes if what.startswith("STATUS=") or "|STATUS=" in what]
    print(f"vboard: {len(notes)} notifications, {len(statuses)} with a status line")

    print(f"vboard: {'PASS' if not fails else 'FAIL'} ({len(fails)} failed checks)")
    return 0 if not fails else 1


if __name__ == "__main__":
    sys.exit(main())
