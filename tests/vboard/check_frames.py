#!/usr/bin/python3
"""Checks a virtual-board run (tests/vboard) on the frames talkface drew on vkms.

    check_frames.py RESULTS_DIR

RESULTS_DIR holds what the guest's /init wrote: frames/frame-NNNNNN.png and frames/frames.tsv
(talkface run --dump-frames), events.txt (the script's marks, same clock as the frames),
talkface.log, rc. The checks are on pixels against the first frames at rest: the caption band
appears while typing, the mouth region changes while speaking and returns to the rest image,
for "hello", for the button's repeat, and for "again" typed after the keyboard was unplugged and
plugged in again. frames.tsv is used only to find frames by time. Prints one line per check;
exit status 0 when all pass. Standard library only (PNG decoding with zlib).
"""
import struct
import sys
import zlib
from pathlib import Path


def read_png(path):
    """RGBA8/RGB8 non-interlaced PNG -> (width, height, channels, rows as bytes)."""
    data = Path(path).read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(f"{path}: not a PNG")
    pos, idat, hdr = 8, [], None
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            hdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
    w, h, depth, ctype, _, _, interlace = hdr
    if depth != 8 or ctype not in (2, 6) or interlace:
        raise ValueError(f"{path}: only 8-bit RGB/RGBA non-interlaced PNGs")
    ch = 4 if ctype == 6 else 3
    raw = zlib.decompress(b"".join(idat))
    stride = w * ch
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for i in range(ch, stride):
                line[i] = (line[i] + line[i - ch]) & 255
        elif f == 2:
            for i in range(stride):
                line[i] = (line[i] + prev[i]) & 255
        elif f == 3:
            for i in range(stride):
                left = line[i - ch] if i >= ch else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                a = line[i - ch] if i >= ch else 0
                b = prev[i]
                c = prev[i - ch] if i >= ch else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, ch, rows


class Frame:
    def __init__(self, path):
        self.w, self.h, self.ch, self.rows = read_png(path)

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
    fails = []

    def check(ok, what):
        print(f"vboard check: {'ok  ' if ok else 'FAIL'} {what}")
        if not ok:
            fails.append(what)

    rc = (res / "rc").read_text().strip() if (res / "rc").exists() else "missing"
    check(rc == "0", f"the guest's test script finished (rc {rc})")
    log = (res / "talkface.log").read_text(errors="replace") if (res / "talkface.log").exists() else ""
    check("kms: /dev/dri/card" in log and "(vkms)" in log, "talkface opened vkms")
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
        frames.append((float(cols[1]), int(cols[0]), cols[2], res / "frames" / f"frame-{int(cols[0]):06d}.png"))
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
    noise = mean_abs_diff(load(rest[0][3]).region(*mouth), ref_mouth)
    check(noise < 0.5, f"rest frames agree with each other (mouth region differs by {noise:.2f})")

    def caption_seen(t0, t1, what):
        ds = [mean_abs_diff(load(p).region(*caption), ref_caption) for _, _, _, p in between(t0, t1)]
        best = max(ds, default=0)
        check(best > 3.0, f"{what}: the caption band changed (max mean diff {best:.1f} grey levels)")
        return best

    def mouth_moved_and_rested(t0, t1, t_rest, what):
        seg = between(t0, t1)
        ds = [mean_abs_diff(load(p).region(*mouth), ref_mouth) for _, _, _, p in seg]
        best = max(ds, default=0)
        moving = sum(d > 2.0 for d in ds)
        # Under TCG the board draws about one frame a second: one clearly open mouth is proof.
        check(best > 4.0 and moving >= 1,
              f"{what}: the mouth moved ({moving} of {len(seg)} frames differ from rest, max {best:.1f})")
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
    said(mark("type again"), mark("idle-after-again"), "again", "again, after the re-plug")
    caption_seen(mark("type hello"), mark("idle-after-hello"), "hello")
    mouth_moved_and_rested(mark("type hello"), mark("idle-after-hello"), mark("button-down 0.2"), "hello")
    mouth_moved_and_rested(mark("button-down 0.2"), mark("idle-after-repeat"), mark("button-down 1.5"),
                           "button: short press repeats")
    caption_seen(mark("type again"), mark("idle-after-again"), "again, after the re-plug")
    mouth_moved_and_rested(mark("type again"), mark("idle-after-again"), mark("sigterm"), "again, after the re-plug")

    # The text typed after the re-plug is not the first text: the caption bands differ.
    def caption_at_typing_end(t0, t1):
        seg = [f for f in between(t0, t1) if f[2] == "speaking"]
        return load(seg[0][3]).region(*caption) if seg else None

    a = caption_at_typing_end(mark("type hello"), mark("idle-after-hello"))
    b = caption_at_typing_end(mark("type again"), mark("idle-after-again"))
    d = mean_abs_diff(a, b) if a and b else 0
    check(d > 1.0, f"the caption of 'again' differs from that of 'hello' ({d:.1f})")

    print(f"vboard: {'PASS' if not fails else 'FAIL'} ({len(fails)} failed checks)")
    return 0 if not fails else 1


if __name__ == "__main__":
    sys.exit(main())
