#!/bin/busybox sh
# /init of the virtual board's initramfs (tests/vboard): brings up vkms, gpio-sim and uhid, runs
# `talkface run --display kms` against them, drives a keyboard and the button, ends it with
# SIGTERM mid-speech, and writes what happened (talkface's log, the frames it dumped, the event
# times, vkms's KMS state before/during/after) as a tar archive onto the virtio disk /dev/vda for
# the host to check (tests/vboard/check_frames.py, tests/vboard/check_kms_state.py).
# Lines starting with "vboard:" on the console are for the host script; the last is
# "vboard: done rc=N".
/bin/busybox --install -s /bin
export PATH=/bin:/usr/bin
mkdir -p /proc /sys /dev /tmp /run
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
mount -t tmpfs tmpfs /tmp
mount -t tmpfs tmpfs /run

out=/tmp/out
: "${VBOARD_MODE:=640x480}" "${VBOARD_WPM:=120}" "${VBOARD_DUMP_EVERY:=1}" "${VBOARD_KEY_MS:=300}"
# The modesetting API of this boot (run.sh boots once per API): --kms-api, and recorded for the
# host's check that talkface's start-up line names it.
: "${VBOARD_KMS_API:=atomic}"
# 1: this boot also runs the sound and agent steps (check_sync.py); run.sh sets it on the first.
: "${VBOARD_SOUND:=1}"
# After the re-plug a longer text: under TCG the board draws about one frame a second, and
# "hello" is said in well under a second. With the voice on, the lips wait for the sound, which
# on a loaded host starts seconds after the Enter: nine words (about 4.5 s of speech) give
# several frames mid-speech even then.
VBOARD_AGAIN="how are you today it is good to see you"
# Issue 16's loop: typed on the keyboard, sent to an agent on the control socket, its answer said.
# The answer is long (about 6 s): under TCG frames come about a second apart.
VBOARD_QUESTION="what is your name"
VBOARD_ANSWER="my name is talkface and I answer the questions you type on the keyboard"
# Lip sync (check_sync.py): one chunk (at most 12 words, one sentence), about 5 s at 120 wpm.
VBOARD_SYNC="one two three four five six seven eight nine ten"
# The sound card goes away mid-speech: long enough (about 9 s) to unbind and bind it within.
# talkface retries the card 0.25, 0.75, 1.75, 3.75 and 7.75 s after it went: about 14 s of text.
VBOARD_LOSS="the sound card goes away while the face keeps on talking and then it comes back again so that the next thing the face says is heard on it as before without a restart"
mkdir -p $out
t0=$(cut -d' ' -f1 /proc/uptime)
log() { echo "vboard: $*"; }
# Event marks for the host, in CLOCK_MONOTONIC seconds (the frames' clock; no suspend here, so
# /proc/uptime is the same clock).
mark() { echo "$(cut -d' ' -f1 /proc/uptime) $*" >>$out/events.txt; log "mark $*"; }
finish() {
  echo "$1" >$out/rc
  dmesg >$out/dmesg.txt
  tar -cf /dev/vda -C $out . && sync
  log "done rc=$1"
  poweroff -f
}
# A talkface still running when a check fails may be stuck: where each of its threads waits
# (kernel stack, wchan, syscall) goes into the results, so a hang names its place.
where_stuck() {
  [ -n "${tf:-}" ] && [ -d /proc/$tf ] || return 0
  for t in /proc/$tf/task/*; do
    echo "== thread ${t##*/} $(cat $t/comm 2>/dev/null) state $(sed -n 's/^State:\t//p' $t/status 2>/dev/null)"
    echo "wchan $(cat $t/wchan 2>/dev/null); syscall $(cat $t/syscall 2>/dev/null)"
    cat $t/stack 2>/dev/null
  done >$out/talkface-threads.txt
  log "talkface was still running: its threads' kernel stacks are in talkface-threads.txt"
  grep -a -E '^(==|wchan)' $out/talkface-threads.txt | head -n 12
}
fail() { log "FAIL: $*"; echo "$*" >>$out/failures.txt; where_stuck; finish 1; }

log "kernel $(uname -r) up at ${t0} s"
for m in configfs virtio_pci virtio_blk uhid hid_generic vkms gpio-sim snd-aloop; do
  modprobe $m || fail "modprobe $m failed"
done
mount -t configfs none /sys/kernel/config || fail "configfs mount"
mount -t debugfs none /sys/kernel/debug || true
log "modules loaded: $(cut -d' ' -f1 /proc/modules | tr '\n' ' ')"

# --- the button: a gpio-sim chip with 8 lines, line 5 named "button" -------------------------
sim=/sys/kernel/config/gpio-sim/vboard
mkdir $sim $sim/bank0 $sim/bank0/line5 || fail "gpio-sim configfs"
echo 8 >$sim/bank0/num_lines
echo vboard-gpio >$sim/bank0/label
echo button >$sim/bank0/line5/name
echo 1 >$sim/live || fail "gpio-sim: live"
chip=$(cat $sim/bank0/chip_name)
dev=$(cat $sim/dev_name)
pull=/sys/devices/platform/$dev/$chip/sim_gpio5/pull
[ -w "$pull" ] || fail "gpio-sim: no $pull"
echo pull-up >$pull  # released (the button is active low)
log "gpio-sim: $chip ($dev), line 5 \"button\", label vboard-gpio"
press() {  # press SECONDS
  mark "button-down $1"
  echo pull-down >$pull
  sleep $1
  echo pull-up >$pull
  mark "button-up"
}

# --- the keyboard: uhid-kbd reads its commands from a fifo -----------------------------------
mkfifo /tmp/kbd
/bin/uhid-kbd </tmp/kbd 2>>$out/uhid-kbd.log &
kbd_pid=$!
exec 3>/tmp/kbd
kbd() { echo "$*" >&3; }
kbd create
for i in $(seq 50); do ls /dev/hidraw* >/dev/null 2>&1 && break; sleep 0.1; done
ls /dev/hidraw* >/dev/null 2>&1 || fail "no /dev/hidraw* after UHID_CREATE2"
log "keyboard: $(ls /dev/hidraw*)"

[ -e /dev/dri/card0 ] || fail "no /dev/dri/card0 (vkms)"

# --- the display's KMS state, for "display restored" (tests/vboard/check_kms_state.py) -------
# debugfs's atomic state of vkms: every plane's crtc and fb, every CRTC's enable/active/mode.
# Before talkface it shows what vkms's fbdev emulation (fbcon) put on the screen.
dri=
for d in /sys/kernel/debug/dri/*; do
  [ "$(cut -d' ' -f1 $d/name 2>/dev/null)" = vkms ] && dri=$d && break
done
[ -n "$dri" ] && [ -r "$dri/state" ] || fail "no vkms state in debugfs (/sys/kernel/debug/dri/*/state)"
kms_state() {  # kms_state NAME: saved as kms-state-NAME.txt in the results
  cat $dri/state >$out/kms-state-$1.txt || fail "cannot read $dri/state"
  mark "kms-state $1"
}
kms_state before

# --- the kiosk -------------------------------------------------------------------------------
cat >/tmp/talkface.conf <<EOF
[display]
mode = $VBOARD_MODE
[input]
sources = hid,gpio
[gpio]
chip = vboard-gpio
line = button
[idle]
blink = false
motion = 0
EOF
export TALKFACE_DATA_DIR=/talkface/data TALKFACE_FACE_DIR=/talkface/face
export XKB_CONFIG_ROOT=/usr/share/X11/xkb
# systemd's side, as packaging/talkface.service sets it up: a notification socket (notify-sink
# logs what arrives, with its time) and a watchdog: 20 s, twice the unit's, as TCG draws about
# ten times slower than a board. The host checks READY=1 after the first frame, the watchdog
# fed all the way through and STOPPING=1 on SIGTERM.
: "${VBOARD_WATCHDOG_S:=20}"
echo "$VBOARD_WATCHDOG_S" >$out/watchdog-s
/bin/notify-sink /run/notify.sock >$out/notify.log 2>&1 &
ns=$!
n=0
while [ ! -S /run/notify.sock ] && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
[ -S /run/notify.sock ] || fail "notify-sink did not make /run/notify.sock: $(cat $out/notify.log)"
echo "$VBOARD_KMS_API" >$out/kms-api
# --- the sound: talkface plays into snd-aloop's card, loop-rec records its other end ----------
# Opened first, at the voices' 16 kHz mono, so the loopback's playback side takes that format.
[ -d /sys/bus/platform/drivers/snd_aloop/snd_aloop.0 ] || fail "no snd_aloop.0 platform device (snd-aloop)"
/bin/loop-rec hw:Loopback,1,0 16000 $out/loop.raw $out/loop-times.txt 2>>$out/loop-rec.log &
rec=$!
n=0
while ! grep -q '^# open' $out/loop-times.txt 2>/dev/null && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
grep -q '^# open' $out/loop-times.txt || fail "loop-rec could not open hw:Loopback,1,0: $(cat $out/loop-rec.log)"
log "sound: snd-aloop card $(cat /proc/asound/Loopback/id 2>/dev/null), recording hw:Loopback,1,0"
log "kms api $VBOARD_KMS_API"
mark "talkface-start"
NOTIFY_SOCKET=/run/notify.sock WATCHDOG_USEC=$((VBOARD_WATCHDOG_S * 1000000)) \
  /bin/talkface run --config /tmp/talkface.conf --display kms --kms-api "$VBOARD_KMS_API" --wpm "$VBOARD_WPM" \
  --dump-frames $out/frames --dump-every "$VBOARD_DUMP_EVERY" --audio-device plughw:Loopback,0,0 \
  --control /run/talkface.sock --on-enter both >$out/talkface.log 2>&1 &
tf=$!

tsv=$out/frames/frames.tsv
last_mode() { tail -n 1 $tsv 2>/dev/null | cut -f3; }
frames() { [ -f $tsv ] && echo $(($(wc -l <$tsv) - 1)) || echo 0; }
# wait_mode MODE SECONDS: until the newest dumped frame is in MODE (the kiosk's own frame log,
# used only to pace the script; the checks are on the pixels).
wait_mode() {
  n=$(($2 * 10))
  while [ $n -gt 0 ]; do
    [ "$(last_mode)" = "$1" ] && return 0
    kill -0 $tf 2>/dev/null || fail "talkface exited early: $(tail -n 3 $out/talkface.log)"
    sleep 0.1
    n=$((n - 1))
  done
  fail "no frame in mode $1 within $2 s (last: $(last_mode), $(frames) frames)"
}
wait_log() {  # wait_log TEXT SECONDS
  n=$(($2 * 10))
  while [ $n -gt 0 ]; do
    grep -q "$1" $out/talkface.log && return 0
    sleep 0.1
    n=$((n - 1))
  done
  fail "talkface never logged \"$1\" within $2 s"
}

wait_log "hid: keyboard" 120  # a loaded build machine: talkface takes long to start
wait_log "gpio: button" 60

# --- the agent: a shell loop on `talkface events` (the initramfs has no python3) that answers
# one question with `talkface say`. on_enter = both: every typed text is said, as before, and
# sent to the agent as a typed event.
agent() {
  /bin/talkface events --control /run/talkface.sock | while read -r line; do
    case $line in
      *'"typed"'*"$VBOARD_QUESTION"*)
        echo "$(cut -d' ' -f1 /proc/uptime) typed: $line" >>$out/agent.log
        /bin/talkface say --control /run/talkface.sock "$VBOARD_ANSWER" >>$out/agent.log 2>&1
        echo "$(cut -d' ' -f1 /proc/uptime) answered, rc $?" >>$out/agent.log ;;
    esac
  done
}
wait_log "control: listening" 60
agent 2>>$out/agent.log &
n=0
while [ "$(grep -c 'control: client' $out/talkface.log)" -lt 1 ] && [ $n -lt 300 ]; do sleep 0.1; n=$((n + 1)); done
log "agent: $(grep 'control: client' $out/talkface.log | head -n 1)"
n=0
while [ "$(frames)" -lt 4 ] && [ $n -lt 900 ]; do
  kill -0 $tf 2>/dev/null || fail "talkface exited early: $(tail -n 3 $out/talkface.log)"
  sleep 0.1
  n=$((n + 1))
done
[ "$(frames)" -ge 4 ] || fail "fewer than 4 frames within 90 s"
# Hold the card open from here on: when talkface's fd is the last one, closing it makes the
# kernel put fbdev's configuration back itself (lastclose), which would hide a talkface that did
# not restore the CRTC. talkface is DRM master by now (it has drawn), so this fd is not.
exec 4<>/dev/dri/card0 || fail "cannot open /dev/dri/card0 to hold it"
mark "rest-reference"
sleep 1

# typeslow TEXT: one key at a time, slowly enough that frames show the caption while typing.
typeslow() {
  rest=$1
  while [ -n "$rest" ]; do
    c=${rest%"${rest#?}"}
    rest=${rest#?}
    kbd "type $c"
    kbd "sleep $VBOARD_KEY_MS"
  done
  kbd "enter"
}
mark "type hello"
typeslow hello
wait_mode speaking 60
mark "speaking"
wait_mode idle 90
mark "idle-after-hello"
sleep 2

press 0.2
wait_mode speaking 60
mark "speaking-repeat"
wait_mode idle 90
mark "idle-after-repeat"
sleep 2
press 1.5
sleep 2

mark "unplug"
kbd destroy
wait_log "removed" 30
mark "replug"
kbd create
n=0
while [ $n -lt 300 ]; do
  [ "$(grep -c 'hid: keyboard' $out/talkface.log)" -ge 2 ] && break
  sleep 0.1
  n=$((n + 1))
done
[ "$(grep -c 'hid: keyboard' $out/talkface.log)" -ge 2 ] || fail "talkface did not find the keyboard again"
mark "type again"
typeslow "$VBOARD_AGAIN"
wait_mode speaking 60
mark "speaking-again"
wait_mode idle 90
mark "idle-after-again"
sleep 2

mark "end-again"

# The sound and agent steps (about as long again as the steps above) run on the first boot of
# each board only (run.sh: VBOARD_SOUND=1): they do not depend on the KMS API.
if [ "$VBOARD_SOUND" = 1 ]; then
  # --- the agent answers what the visitor typed (issue 16) --------------------------------------
  mark "type question"
  kbd "type $VBOARD_QUESTION"
  kbd "enter"
  n=0
  while ! grep -q "	$VBOARD_ANSWER	" $tsv && [ $n -lt 900 ]; do sleep 0.1; n=$((n + 1)); done
  grep -q "	$VBOARD_ANSWER	" $tsv || fail "the agent's answer was never said: $(cat $out/agent.log)"
  mark "answer"
  wait_mode idle 90
  mark "idle-after-answer"

  # --- lip sync: a text of one chunk, typed at full speed; check_sync.py compares each frame's
  # track time with the sound loop-rec heard at its predicted flip.
  mark "type sync"
  kbd "type $VBOARD_SYNC"
  kbd "enter"
  wait_mode speaking 60
  wait_mode idle 90
  mark "idle-after-sync"

  # --- the sound card goes away mid-speech and comes back: snd-aloop's platform device is
  # unbound from its driver (the card and its PCMs go, as when a USB speaker is pulled) and bound
  # again. talkface must say so once each way, keep the lips going on the frame clock, and play
  # the next utterance (the long text below) on the card again.
  aloop=/sys/bus/platform/drivers/snd_aloop
  mark "type loss"
  kbd "type $VBOARD_LOSS"
  kbd "enter"
  wait_mode speaking 60
  sleep 1
  mark "unbind"
  echo snd_aloop.0 >$aloop/unbind || fail "cannot unbind snd_aloop.0"
  wait_log "went away (No such device)" 30
  sleep 4
  mark "rebind"
  echo snd_aloop.0 >$aloop/bind || fail "cannot bind snd_aloop.0 again"
  wait_log "is back" 30
  mark "card-back"
  wait_mode idle 90
  mark "idle-after-loss"
fi

# --- SIGTERM mid-speech: talkface must leave its frame loop, restore the CRTC and exit 0 -----
# About eight seconds of speech at 120 words a minute, typed at full speed (80 ms a key): the
# text is not checked, only that the kiosk is speaking when the signal comes.
mark "type long"
kbd "type the quick brown fox jumps over the lazy dog while the kiosk keeps on talking to you"
kbd "enter"
wait_mode speaking 60
mark "speaking-long"
sleep 1
[ "$(last_mode)" = speaking ] || fail "the long text was no longer being said 1 s after it began (last: $(last_mode))"
kms_state during
mark "sigterm"
kill -TERM $tf
# The shell reaps its children only in `wait`: an exited talkface is a zombie until then.
alive() { s=$(cut -d' ' -f3 /proc/$tf/stat 2>/dev/null); [ -n "$s" ] && [ "$s" != Z ]; }
: "${VBOARD_EXIT_S:=30}"
n=$((VBOARD_EXIT_S * 10))
while alive && [ $n -gt 0 ]; do
  sleep 0.1
  n=$((n - 1))
done
if alive; then
  kill -KILL $tf
  wait $tf
  fail "talkface still running $VBOARD_EXIT_S s after SIGTERM mid-speech: $(tail -n 2 $out/talkface.log)"
fi
wait $tf
rc=$?
mark "talkface-exit $rc"
kms_state after  # the card still held open (fd 4): this is what talkface put back
exec 4<&-
kms_state after-close  # the kernel's lastclose (fbdev restore) on top: for information
kill -TERM $rec
wait $rec
if [ "$VBOARD_SOUND" = 1 ]; then
  # The sync text's samples as the voice makes them (the same binary, options and voice), for
  # check_sync.py to find them in the recording.
  /bin/talkface track --wpm "$VBOARD_WPM" --audio $out/sync-ref.wav "$VBOARD_SYNC" >/dev/null 2>>$out/talkface-track.log ||
    fail "talkface track --audio failed: $(tail -n 2 $out/talkface-track.log)"
  echo "$VBOARD_SYNC" >$out/sync-text
  echo "$VBOARD_ANSWER" >$out/agent-answer
fi
kbd quit
exec 3>&-
wait $kbd_pid
kill $ns
[ $rc -eq 0 ] || fail "talkface exited with $rc after SIGTERM mid-speech: $(tail -n 3 $out/talkface.log)"
# The KMS path says it stopped on the signal, then prints its run summary; a failed restore
# logs "kms: could not restore".
grep -q '^run: stopped by a signal; restoring the display' $out/talkface.log || fail "talkface's log does not say it stopped on SIGTERM: $(tail -n 3 $out/talkface.log)"
grep -q '^run: [0-9]* frames' $out/talkface.log || fail "talkface's log has no run summary after SIGTERM: $(tail -n 3 $out/talkface.log)"
grep -q 'could not restore' $out/talkface.log && fail "talkface: $(grep 'could not restore' $out/talkface.log)"
finish 0
