#!/usr/bin/python3
"""Checks that talkface put the display back after SIGTERM mid-speech (tests/vboard).

    check_kms_state.py RESULTS_DIR

RESULTS_DIR holds kms-state-{before,during,after,after-close}.txt: vkms's atomic state from
debugfs (/sys/kernel/debug/dri/N/state), read by the guest's /init before talkface started,
while it was speaking (just before the SIGTERM), after it exited with the card still held open
by /init (so the kernel's lastclose, which restores fbdev itself, has not run: what is seen is
what talkface put back) and after /init closed the card too (for information). talkface.log
names the CRTC and the plane talkface drove ("CRTC 35, plane 31"; with the legacy API only the
CRTC, and the plane is the first that showed it before talkface started).

Checks: while talkface ran, its plane showed another framebuffer than before (so the
comparison can fail); after it exited, the plane shows the framebuffer it showed before, on the
same CRTC, and the CRTC has the mode and the enable/active state it had before. Prints one line
per check; exit status 0 when all pass. Standard library only.
"""
import re
import sys
from pathlib import Path

from checklist import Checklist


def parse_state(text):
    """debugfs 'state' -> {("plane"|"crtc"|"connector", id): {key: value}}.

    Top-level lines are "plane[31]: plane-0"; their properties follow one tab in as "key=value"
    (the CRTC's mode as 'mode: "640x480": 60 25175 ...'); the fb's details are two tabs in and
    kept with an "fb." prefix, the first of each name (fb.allocated by, fb.size, ...).
    """
    objs = {}
    cur = None
    for line in text.splitlines():
        m = re.match(r"^(plane|crtc|connector)\[(\d+)\]: (.*)$", line)
        if m:
            cur = objs.setdefault((m.group(1), int(m.group(2))), {"name": m.group(3)})
            continue
        if cur is None or not line.startswith("\t"):
            continue
        depth = len(line) - len(line.lstrip("\t"))
        body = line.strip()
        if body.startswith("mode:"):
            cur["mode"] = body[len("mode:"):].strip()
        elif "=" in body:
            k, _, v = body.partition("=")
            if depth == 1:
                cur[k.strip()] = v.strip()
            else:  # the fb's own size, not its buffer object's (deeper, later)
                cur.setdefault("fb." + k.strip(), v.strip())
    return objs


def describe(objs, plane, crtc):
    p, c = objs.get(("plane", plane), {}), objs.get(("crtc", crtc), {})
    fb = p.get("fb", "?")
    if fb not in ("0", "?"):
        fb += f" ({p.get('fb.allocated by', '?')}, {p.get('fb.size', '?')})"
    return (f"plane {plane}: crtc={p.get('crtc', '?')} fb={fb}; crtc {crtc}: enable={c.get('enable', '?')} "
            f"active={c.get('active', '?')} mode={c.get('mode', 'none')}")


def main():
    res = Path(sys.argv[1])
    check = Checklist()
    fails = check.fails

    log = (res / "talkface.log").read_text(errors="replace") if (res / "talkface.log").exists() else ""
    # Atomic names its CRTC and plane; the legacy API drives a CRTC only ("legacy, CRTC 35;"),
    # and its plane is then the one showing that CRTC before talkface started (the primary).
    m = re.search(r"kms: \S+ \(vkms\).*?CRTC (\d+)(?:, plane (\d+))?", log)
    if not m:
        print("vboard check: FAIL talkface.log does not name its CRTC ('CRTC N[, plane M]')")
        return 1
    crtc = int(m.group(1))

    states = {}
    for name in ("before", "during", "after", "after-close"):
        path = res / f"kms-state-{name}.txt"
        if not path.exists():
            print(f"vboard check: FAIL no {path.name} in the results")
            return 1
        states[name] = parse_state(path.read_text(errors="replace"))
    if m.group(2):
        plane = int(m.group(2))
    else:
        crtc_name = states["before"].get(("crtc", crtc), {}).get("name")
        shown = sorted(i for (kind, i), o in states["before"].items()
                       if kind == "plane" and crtc_name and o.get("crtc") == crtc_name)
        if not shown:
            print(f"vboard check: FAIL no plane showed CRTC {crtc} ({crtc_name}) before talkface started")
            return 1
        plane = shown[0]
        print(f"vboard kms: legacy API: plane {plane}, the first that showed CRTC {crtc} before")
    for name in states:
        print(f"vboard kms {name:>11}: {describe(states[name], plane, crtc)}")

    def plane_of(name):
        return states[name].get(("plane", plane), {})

    def crtc_of(name):
        return states[name].get(("crtc", crtc), {})

    check(("plane", plane) in states["before"] and ("crtc", crtc) in states["before"],
          f"the state before talkface lists plane {plane} and CRTC {crtc}")
    before_fb, during_fb, after_fb = (plane_of(n).get("fb") for n in ("before", "during", "after"))
    check(during_fb not in (None, "0", before_fb),
          f"while talkface ran its plane showed another framebuffer (fb {during_fb}, before: fb {before_fb})")
    check(after_fb == before_fb and plane_of("after").get("crtc") == plane_of("before").get("crtc"),
          f"after SIGTERM the plane shows the framebuffer of before (fb {after_fb} on {plane_of('after').get('crtc')}, "
          f"before: fb {before_fb} on {plane_of('before').get('crtc')})")
    for key in ("mode", "enable", "active"):
        a, b = crtc_of("after").get(key, "none"), crtc_of("before").get(key, "none")
        check(a == b, f"after SIGTERM the CRTC's {key} is that of before ({a!r}, before: {b!r})")

    print(f"vboard: display {'restored' if not fails else 'NOT restored'} ({len(fails)} failed checks)")
    return 0 if not fails else 1


if __name__ == "__main__":
    sys.exit(main())
