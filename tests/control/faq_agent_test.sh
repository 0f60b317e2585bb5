#!/bin/sh
# faq_agent_test.sh TALKFACE_BIN WORK_DIR: examples/faq-agent against a headless kiosk whose
# scripted visitor types "where is the exit" and presses Enter (on_enter = send). The agent must
# get the typed event and answer from the FAQ, the answer must be said to its end, and the
# kiosk must finish the script and exit 0 with one utterance said. 10 fps: under the sanitizers
# the CPU renderer draws about 3 frames a second, and the test needs some 10 s of the kiosk's clock.
set -eu
bin=$1 work=$2
here=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$work"
sock=$work/control.sock
rm -f "$sock"
"$bin" run --display headless --renderer cpu --size 160x90 --fps 10 --out "$work/faq.y4m" \
  --script "$here/examples/faq-agent/visitor.script" --max-seconds 60 \
  --control "$sock" --on-enter send 2>"$work/kiosk.log" &
kiosk=$!
i=0
while [ ! -S "$sock" ]; do
  i=$((i + 1))
  if [ $i -gt 300 ]; then echo "no socket at $sock"; kill $kiosk; exit 1; fi
  sleep 0.1
done
if ! timeout 150 python3 "$here/examples/faq-agent/faq_agent.py" --control "$sock" --once >"$work/agent.log" 2>&1; then
  echo "faq_agent failed:"; cat "$work/agent.log"; kill $kiosk 2>/dev/null; exit 1
fi
cat "$work/agent.log"
grep -q "asked 'where is the exit', answering 'The exit is behind you" "$work/agent.log" ||
  { echo "the agent did not answer from the FAQ"; kill $kiosk 2>/dev/null; exit 1; }
grep -q "said (done)" "$work/agent.log" || { echo "the answer was not said to its end"; exit 1; }
if ! wait $kiosk; then echo "the kiosk failed:"; cat "$work/kiosk.log"; exit 1; fi
grep -q " 1 utterances said" "$work/kiosk.log" || { echo "kiosk summary:"; tail -3 "$work/kiosk.log"; exit 1; }
echo "faq_agent: typed question answered and said; kiosk exited 0"
