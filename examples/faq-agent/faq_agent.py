#!/usr/bin/env python3
"""An example agent for talkface's control socket (docs/control.md), Python standard library only.

It answers the visitor's typed questions from a FAQ text file by keyword match: the kiosk runs with
`on_enter = send`, so Enter gives the text to this agent as a `typed` event; the agent picks the
entry whose question shares the most words with it and says the answer (or says it does not know).

    faq_agent.py [--control PATH] [--faq FILE] [--once]

--once: answer one question, wait until the answer has been said, and exit (for tests).
"""
import argparse
import json
import os
import re
import socket
import sys

STOP_WORDS = {"a", "an", "the", "is", "are", "do", "does", "i", "you", "we", "what", "where", "when",
              "how", "there", "to", "of", "in", "on", "it", "me", "my", "can", "get"}


def words(text):
    return {w for w in re.findall(r"[a-z']+", text.lower()) if w not in STOP_WORDS}


def load_faq(path):
    entries, q = [], None
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if line.startswith("Q:"):
                q = line[2:].strip()
            elif line.startswith("A:") and q is not None:
                entries.append((words(q), line[2:].strip()))
                q = None
    if not entries:
        sys.exit("faq_agent: %s: no Q:/A: entries" % path)
    return entries


def answer(entries, question):
    asked = words(question)
    score, best = max(((len(asked & keys), a) for keys, a in entries), key=lambda e: e[0])
    return best if score > 0 else "Sorry, I do not know that. Please ask at the desk."


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--control", default=os.environ.get("TALKFACE_CONTROL", "/run/talkface/control.sock"))
    p.add_argument("--faq", default=os.path.join(here, "faq.txt"))
    p.add_argument("--once", action="store_true")
    args = p.parse_args()
    entries = load_faq(args.faq)
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        sock.connect(args.control)
    except OSError as e:
        sys.exit("faq_agent: control socket %s: %s" % (args.control, e.strerror))
    stream = sock.makefile("rwb")

    def send(obj):
        stream.write((json.dumps(obj) + "\n").encode())
        stream.flush()

    send({"cmd": "hello", "id": "hello"})
    pending = None  # the utterance of the answer being said, with --once
    for raw in stream:
        msg = json.loads(raw)
        if msg.get("event") == "typed":
            reply = answer(entries, msg["text"])
            print("faq_agent: asked %r, answering %r" % (msg["text"], reply), flush=True)
            pending = "answer-%d" % os.getpid()
            send({"cmd": "say", "id": pending, "text": reply})
        elif msg.get("ok") is False:
            print("faq_agent: refused: %s" % msg["error"], file=sys.stderr, flush=True)
        elif msg.get("event") == "utterance-end" and msg.get("utterance") == pending:
            print("faq_agent: said (%s)" % msg["status"], flush=True)
            if args.once:
                return 0
            pending = None
    return 0


if __name__ == "__main__":
    sys.exit(main())
