#!/usr/bin/python3
"""Checks a run of the systemd virtual board (tests/vboard/systemd) on the host.

    check_board.py RESULTS_DIR

RESULTS_DIR holds what guest.sh wrote: checks.txt (one "NAME ok|FAIL WHAT" line per check made
in the guest: install, start, socket permissions, watchdog, purge), rc, and vkms's atomic state
from debugfs at four moments: before the package, with the kiosk running, while it spoke the
agent's text (eight times, half a second apart), and after the watchdog restarted it
(kms-state-*.txt, read with check_kms_state.parse_state). The display checks: before, no
framebuffer of talkface's; then a plane showed a framebuffer allocated by talkface on an active
CRTC, while it spoke more than one of them in turn (the face kept drawing: page flips), and after
the restart one allocated by the new process. Every
check of the guest must be there and pass. Prints one line per check; exit status 0 when all
pass. Standard library only.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from check_kms_state import parse_state  # noqa: E402
from checklist import Checklist  # noqa: E402

# What guest.sh checks, in its order: a run that stopped early misses some, which fails.
GUEST_CHECKS = [
    "install", "enabled", "user", "start", "running", "rundir", "socket", "member-say", "peercred",
    "stranger-refused", "watchdog-restart", "watchdog-timeout", "purge", "purged-status",
    "unit-gone", "process-gone", "account-gone", "files-gone", "rundir-gone",
]


def talkface_planes(objs):
    """{plane id: (fb id, crtc name)} of the planes showing a framebuffer talkface allocated."""
    return {i: (o.get("fb"), o.get("crtc")) for (kind, i), o in objs.items()
            if kind == "plane" and o.get("fb") not in (None, "0") and "talkface" in o.get("fb.allocated by", "")}


def crtc_active(objs, name):
    return any(kind == "crtc" and o.get("name") == name and o.get("active") == "1"
               for (kind, _), o in objs.items())


def main():
    res = Path(sys.argv[1])
    check = Checklist()

    seen = {}
    path = res / "checks.txt"
    for line in (path.read_text(errors="replace").splitlines() if path.exists() else []):
        name, _, rest = line.partition(" ")
        verdict, _, what = rest.partition(" ")
        seen[name] = verdict
        check(verdict == "ok", f"guest {name}: {what}")
    for name in GUEST_CHECKS:
        if name not in seen:
            check(False, f"guest {name}: not reached (the board's script stopped before it)")

    states = {}
    # guest.sh samples 8 to 40 times while the agent's sentence is spoken.
    speaking = sorted((p.stem[len("kms-state-"):] for p in res.glob("kms-state-speaking-*.txt")),
                      key=lambda n: int(n.rsplit("-", 1)[1]))
    check(len(speaking) >= 8, f"vkms was sampled at least 8 times while speaking ({len(speaking)})")
    for name in ["before", "running"] + speaking + ["restarted"]:
        p = res / f"kms-state-{name}.txt"
        states[name] = parse_state(p.read_text(errors="replace")) if p.exists() else None
        if states[name] is None:
            check(False, f"vkms state '{name}' is in the results ({p.name})")
    if all(s is not None for s in states.values()):
        shown = {n: talkface_planes(s) for n, s in states.items()}
        for n, planes in shown.items():
            print(f"vboard kms {n:>9}: talkface's framebuffers on planes {planes or 'none'}")
        check(not shown["before"], "before the package, no plane shows a framebuffer of talkface's")
        for n in ["running"] + speaking + ["restarted"]:
            planes = shown[n]
            check(bool(planes) and all(crtc_active(states[n], c) for _, c in planes.values()),
                  f"{n}: a plane shows talkface's framebuffer on an active CRTC ({planes or 'none'})")
        speak_fbs = {fb for n in speaking for fb, _ in shown[n].values()}
        check(len(speak_fbs) > 1,
              f"while speaking, talkface's plane showed {len(speak_fbs)} framebuffers in turn "
              f"(fb {sorted(speak_fbs)}; more than one: it kept drawing)")
        rc = (res / "rc").read_text().strip() if (res / "rc").exists() else "?"
        check(rc == "0", f"the board's script ended with rc {rc}")

    print(f"vboard: systemd board {'PASS' if not check.fails else 'FAIL'} ({len(check.fails)} failed checks)")
    return 0 if not check.fails else 1


if __name__ == "__main__":
    sys.exit(main())
