#!/usr/bin/env python3
"""Soak run of the kiosk (docs/reliability.md): `talkface run --display headless` on a simulated
clock for FRAMES frames of continuous scripted typing and speaking, with --stats lines checked:

  * resident memory after warm-up (the first WARMUP stats line) vs the end grows by <= 1 MB,
  * no GL error on any stats line (a GL error in a frame already stops the run, exit 4),
  * the census of live GL objects never changes after warm-up (no leaked texture, buffer, ...).

Not a CTest case (it runs for an hour or more): scripts/soak.sh runs it.
usage: soak.py TALKFACE_BIN DATA_DIR [--frames N] [--fps N] [--size WxH] [--renderer gles2|cpu]
               [--stats-every S] [--warmup-s S] [--out FILE] [--keep DIR]"""
import argparse, os, re, shutil, subprocess, sys, tempfile, time

SENTENCES = [
    "hello there, how are you today?",
    "the quick brown fox jumps over the lazy dog.",
    "I'm at 10% of 1,999 o'clock!",
    "Dr. Smith paid $5 for 21st-century NASA tech.",
    "blorptastic zorgle, XYZ and a café.",
    "one two three four five six seven eight nine ten",
]


def make_script(seconds):
    """Typing and speaking without pause: type a sentence, Enter, type the next while it is said;
    now and then a correction, the button (repeat), and the keyboard pulled and put back."""
    lines, t, n = ["pace 0.06"], 0.5, 0
    while t < seconds - 5:
        s = SENTENCES[n % len(SENTENCES)]
        lines.append(f"{t:.3f} type {s}")
        t += len(s.encode()) * 0.06 + 0.05
        if n % 7 == 3:
            lines.append(f"{t:.3f} key backspace")
            t += 0.05
        lines.append(f"{t:.3f} key enter")
        t += 0.3
        if n % 11 == 5:
            lines.append(f"{t:.3f} button short")
            t += 0.2
        if n % 13 == 7:
            lines.append(f"{t:.3f} type half a sente")
            t += 1.0
            lines.append(f"{t:.3f} unplug")
            lines.append(f"{t + 0.5:.3f} plug")
            t += 0.6
            lines.append(f"{t:.3f} key enter")
            t += 0.3
        n += 1
    lines.append(f"{seconds:.3f} end")
    return "\n".join(lines) + "\n", n


STATS = re.compile(r"stats: frame (\d+) t ([\d.]+) rss_kb (-?\d+)(?: gl_errors (\S+) gl_objects (\d+) \(([^)]*)\))?")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("talkface")
    ap.add_argument("data_dir")
    ap.add_argument("--frames", type=int, default=100000)
    ap.add_argument("--fps", type=int, default=30)
    ap.add_argument("--size", default="160x120")
    ap.add_argument("--renderer", default="gles2")
    ap.add_argument("--stats-every", type=float, default=60.0)
    ap.add_argument("--warmup-s", type=float, default=120.0)
    ap.add_argument("--max-growth-kb", type=int, default=1024)
    ap.add_argument("--out", default="/dev/null")
    ap.add_argument("--keep", help="folder for the script and the log (else a temporary one)")
    a = ap.parse_args()

    seconds = a.frames / a.fps
    work = a.keep or tempfile.mkdtemp(prefix="talkface-soak-")
    os.makedirs(work, exist_ok=True)
    script, sentences = make_script(seconds)
    with open(os.path.join(work, "soak.script"), "w") as f:
        f.write(script)
    log_path = os.path.join(work, "soak.log")
    cmd = [a.talkface, "run", "--display", "headless", "--data-dir", a.data_dir, "--script",
           os.path.join(work, "soak.script"), "--out", a.out, "--size", a.size, "--fps", str(a.fps),
           "--renderer", a.renderer, "--stats", str(a.stats_every), "--max-seconds", str(seconds + 10)]
    print("soak:", " ".join(cmd), flush=True)
    print(f"soak: {a.frames} frames = {seconds:.0f} s simulated, {sentences} sentences, "
          f"{script.count(chr(10))} script lines; log {log_path}", flush=True)
    start = time.monotonic()
    with open(log_path, "w") as log:
        code = subprocess.call(cmd, stdout=subprocess.DEVNULL, stderr=log)
    wall = time.monotonic() - start
    text = open(log_path).read()
    stats = [m for m in STATS.finditer(text)]
    frames_done = re.search(r"run: (\d+) frames, (\d+) utterances said, (\d+) dropped", text)
    problems = []
    if code != 0:
        problems.append(f"talkface exited {code}: {text[-500:]}")
    if not frames_done or int(frames_done.group(1)) < a.frames:
        problems.append(f"ran {frames_done.group(1) if frames_done else '?'} frames, wanted {a.frames}")
    warm = [m for m in stats if float(m.group(2)) >= a.warmup_s]
    if len(warm) < 2:
        problems.append(f"{len(warm)} stats lines after warm-up: too few")
    else:
        rss0, rss1 = int(warm[0].group(3)), int(warm[-1].group(3))
        peak = max(int(m.group(3)) for m in warm)
        print(f"soak: rss after warm-up (t {float(warm[0].group(2)):.0f} s) {rss0} kB, at the end "
              f"(t {float(warm[-1].group(2)):.0f} s) {rss1} kB, growth {rss1 - rss0} kB, peak {peak} kB; "
              f"first line {stats[0].group(3)} kB")
        if rss1 - rss0 > a.max_growth_kb:
            problems.append(f"resident memory grew {rss1 - rss0} kB after warm-up (limit {a.max_growth_kb})")
        if warm[0].group(4) is not None:
            errors = {m.group(4) for m in stats}
            census = {(m.group(5), m.group(6)) for m in warm}
            print(f"soak: gl errors {sorted(errors)}; gl objects after warm-up {sorted(census)}")
            if errors != {"none"}:
                problems.append(f"GL errors: {errors}")
            if len(census) != 1:
                problems.append(f"GL objects changed after warm-up: {census}")
    if frames_done:
        print(f"soak: {frames_done.group(1)} frames, {frames_done.group(2)} utterances said, "
              f"{frames_done.group(3)} dropped, {wall:.0f} s wall ({int(frames_done.group(1)) / wall:.0f} frames/s)")
    for p in problems:
        print("soak: FAIL:", p)
    print("soak:", "FAIL" if problems else "ok")
    if problems or a.keep:
        print("soak: the script and the log are in", work)
    else:
        shutil.rmtree(work, ignore_errors=True)  # a passing run leaves nothing in /tmp
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
