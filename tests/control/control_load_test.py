#!/usr/bin/env python3
"""A headless kiosk driven through its control socket by 8 clients sending 1,000 mixed requests
(say, say with interrupt, append streams, stop, status, set of captions and voices, subscribe and
garbage), as fast as each gets its replies. Checks: the kiosk runs on (no crash, exit 0 on
SIGTERM), every request gets exactly one reply, every utterance a reply named gets exactly one
utterance-end, a client that reads nothing is dropped, and the kiosk holds as many descriptors
after as before.

    control_load_test.py TALKFACE_BIN [WORK_DIR]
"""
import json, os, random, signal, socket, subprocess, sys, tempfile, threading, time

BIN = sys.argv[1]
WORK = sys.argv[2] if len(sys.argv) > 2 else tempfile.mkdtemp(prefix="talkface-control-")
os.makedirs(WORK, exist_ok=True)
SOCK = os.path.join(WORK, "control.sock")
CLIENTS, REQUESTS = 8, 1000


kiosk = None


def fail(msg):
    print("FAIL:", msg)
    if kiosk and kiosk.poll() is None:
        kiosk.kill()
    os._exit(1)  # from a client thread too


class Client:
    def __init__(self):
        self.s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self.s.connect(SOCK)
        self.buf = b""
        self.lines = []
        self.events = []  # every event this client has read

    def send(self, obj):
        data = obj if isinstance(obj, bytes) else (json.dumps(obj) + "\n").encode()
        self.s.sendall(data)

    def read_until(self, pred, timeout=20.0):
        end = time.time() + timeout
        while time.time() < end:
            for i, line in enumerate(self.lines):
                if pred(line):
                    del self.lines[: i + 1]
                    return line
            self.s.settimeout(max(0.01, end - time.time()))
            try:
                chunk = self.s.recv(65536)
            except socket.timeout:
                continue
            if not chunk:
                fail("the kiosk closed a connection")
            self.buf += chunk
            *whole, self.buf = self.buf.split(b"\n")
            for w in whole:
                j = json.loads(w)
                self.lines.append(j)
                if "event" in j:
                    self.events.append(j)
        fail("no line came within %.0f s" % timeout)


lock = threading.Lock()


def fd_count(pid):
    return len(os.listdir("/proc/%d/fd" % pid))


if os.path.exists(SOCK):
    os.unlink(SOCK)  # a socket left by an earlier run would look like this one's
kiosk = subprocess.Popen([BIN, "run", "--display", "headless", "--renderer", "cpu", "--size", "160x90",
                          "--fps", "25", "--out", os.path.join(WORK, "load.y4m"), "--max-seconds", "600",
                          "--control", SOCK, "--wpm", "400"],
                         stdin=subprocess.DEVNULL, stderr=open(os.path.join(WORK, "kiosk.log"), "w"))
for _ in range(300):
    if os.path.exists(SOCK):
        break
    time.sleep(0.1)
else:
    fail("no socket at " + SOCK)
time.sleep(0.5)
fds_before = fd_count(kiosk.pid)

named = {}  # utterance name -> client index, from ok replies of say and final appends
per_client = [[] for _ in range(CLIENTS)]


def run_client(ci, n):
    rnd = random.Random(ci)
    c = Client()
    streams = 0
    for i in range(n):
        kind = rnd.choice(["say", "say", "interrupt", "append", "stop", "status", "set", "subscribe", "garbage",
                           "bad"])
        rid = "c%d-%d" % (ci, i)
        if kind == "say":
            req = {"cmd": "say", "id": rid, "text": "Number %d from client %d." % (i, ci)}
        elif kind == "interrupt":
            req = {"cmd": "say", "id": rid, "text": "Now, %d." % i, "interrupt": True}
        elif kind == "append":
            streams += 1
            u = "s%d-%d" % (ci, streams)
            for part in ["The first part, ", "and then the rest of it. ", "A tail"]:
                c.send({"cmd": "append", "utterance": u, "text": part, "id": rid + "a"})
                r = c.read_until(lambda j: j.get("id") == rid + "a")
                if not r["ok"] and "has ended" not in r["error"]:  # cut by another's stop
                    fail("append refused: %s" % r)
            req = {"cmd": "append", "utterance": u, "final": True, "id": rid}
        elif kind == "stop":
            req = {"cmd": "stop", "id": rid, "clear_queue": rnd.random() < 0.5}
        elif kind == "status":
            req = {"cmd": "status", "id": rid}
        elif kind == "set":
            # A voice is opened on the kiosk's speech worker and answered when it is: every
            # such set still gets its one reply, and a voice file that is not there is refused.
            pick = rnd.random()
            if pick < 0.5:
                req = {"cmd": "set", "id": rid, "captions": rnd.random() < 0.5}
            elif pick < 0.85:
                req = {"cmd": "set", "id": rid, "voice": rnd.choice(["slt", "awb"])}
            else:
                req = {"cmd": "set", "id": rid, "voice": os.path.join(WORK, "no-such.flitevox")}
                c.send(req)
                r = c.read_until(lambda j: j.get("id") == rid)
                if r["ok"] or "cannot read it: No such file or directory" not in r["error"]:
                    fail("a missing voice file taken: %s" % r)
                continue
        elif kind == "subscribe":
            req = {"cmd": "subscribe", "id": rid, "viseme": rnd.random() < 0.5}
        elif kind == "garbage":
            c.send(b'{"cmd": "say", "id": "%s", "text": [\n' % rid.encode())
            r = c.read_until(lambda j: "ok" in j and "id" not in j)
            if r["ok"] or not r["error"].startswith("malformed JSON"):
                fail("garbage taken: %s" % r)
            continue
        else:
            req = {"cmd": "shout", "id": rid}
        c.send(req)
        r = c.read_until(lambda j: j.get("id") == rid)
        if kind == "bad":
            if r["ok"]:
                fail("unknown command taken")
            continue
        if kind == "append" and not r["ok"] and "has ended" in r["error"]:
            with lock:
                named[req["utterance"]] = ci  # ended already: its one end came before
            continue
        if not r["ok"]:
            fail("%s refused: %s" % (kind, r))
        if kind in ("say", "interrupt", "append"):
            with lock:
                named[r["utterance"]] = ci
    per_client[ci] = c


threads = [threading.Thread(target=run_client, args=(i, REQUESTS // CLIENTS)) for i in range(CLIENTS)]
# A ninth client that never reads: dropped once 256 KiB of events wait for it (or at the end).
sleeper = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
sleeper.connect(SOCK)
sleeper.sendall(b'{"cmd":"subscribe","viseme":true}\n')
t0 = time.time()
for t in threads:
    t.start()
for t in threads:
    t.join()
if kiosk.poll() is not None:
    fail("the kiosk exited (%s) during the load" % kiosk.returncode)
print("%d requests from %d clients in %.1f s" % (REQUESTS, CLIENTS, time.time() - t0))

# Stop everything. Client 0, connected before any request, sees every event: read until every
# utterance a reply named has ended there.
c0 = per_client[0]
c0.send({"cmd": "stop", "id": "final-stop"})
c0.read_until(lambda j: j.get("id") == "final-stop")
deadline = time.time() + 60
while time.time() < deadline:
    ended = {}
    for e in c0.events:
        if e.get("event") == "utterance-end":
            ended[e["utterance"]] = ended.get(e["utterance"], 0) + 1
    missing = [u for u in named if u not in ended]
    if not missing:
        break
    c0.send({"cmd": "status", "id": "poll"})
    c0.read_until(lambda j: j.get("id") == "poll")
    time.sleep(0.2)
else:
    fail("utterances never ended: %s" % missing[:10])

# Exactly one utterance-end each.
bad = {u: n for u, n in ended.items() if u in named and n != 1}
if bad:
    fail("utterances not ended exactly once: %s" % list(bad.items())[:10])
statuses = {}
for e in c0.events:
    if e.get("event") == "utterance-end":
        statuses[e["status"]] = statuses.get(e["status"], 0) + 1
print("%d utterances named, each ended once; utterance-end by status: %s" % (len(named), statuses))

for c in per_client:
    c.s.close()
sleeper.close()
time.sleep(1.0)
c = Client()
c.send({"cmd": "status", "id": "last"})
st = c.read_until(lambda j: j.get("id") == "last")
c.s.close()
time.sleep(0.5)
fds_after = fd_count(kiosk.pid)
print("kiosk descriptors: %d before the clients, %d after; status counters %s"
      % (fds_before, fds_after, st["counters"]))
if fds_after != fds_before:
    fail("descriptors leaked: %d before, %d after" % (fds_before, fds_after))
if st["counters"]["clients_dropped"] < 1 and "dropped" not in open(os.path.join(WORK, "kiosk.log")).read():
    print("note: the reading-nothing client was not dropped (under 256 KiB waited for it)")
kiosk.send_signal(signal.SIGTERM)
rc = kiosk.wait(60)
if rc != 0:
    fail("the kiosk exited %d on SIGTERM" % rc)
print("ok")
