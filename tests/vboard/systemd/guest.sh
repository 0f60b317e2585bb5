#!/bin/bash
# The systemd board's test, run inside the guest by vboard.service (tests/vboard/systemd/
# make-root.sh) once Debian 12 is up with systemd as PID 1. It installs the project's .deb as a
# user would, starts the unit, and checks it as shipped: the kiosk draws on vkms, group talkface
# may use the control socket and nobody else may, the watchdog restarts a kiosk stopped with
# SIGSTOP, and `apt-get purge` leaves nothing behind. Each check is a line "NAME ok|FAIL WHAT" in
# checks.txt; the results (checks, vkms's KMS states, the journal, apt's output) go back to the
# host as a tar archive on /dev/vdb, the disk this script came from (run.sh, check_board.py).
# Lines starting with "vboard:" reach the host's console log; the last is "vboard: done rc=N".
set -u
in=/vboard out=/vboard/out
mkdir -p $out
# shellcheck source=/dev/null
. $in/env
: "${VBOARD_WATCHDOG_S:=30}" "${VBOARD_START_S:=600}"
export DEBIAN_FRONTEND=noninteractive LC_ALL=C.UTF-8
log() { echo "vboard: $*"; }
fails=0
check() {  # check NAME OK(0|1) WHAT
  local r=ok
  [ "$2" -eq 0 ] || { r=FAIL; fails=$((fails + 1)); }
  echo "$1 $r $3" >>$out/checks.txt
  log "check $r $1: $3"
}
finish() {
  systemctl status --no-pager -l talkface >$out/talkface-status.txt 2>&1
  journalctl -b --no-pager -o short-monotonic >$out/journal.txt 2>&1
  dmesg >$out/dmesg.txt
  echo "$1" >$out/rc
  tar -cf /dev/vdb -C $out . && sync
  log "done rc=$1"
  poweroff -f
}
# uptime in seconds, for the host's timing lines
now() { cut -d' ' -f1 /proc/uptime; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
prop() { systemctl show -P "$1" talkface.service; }
# wait_for SECONDS CMD...: until CMD succeeds, polled twice a second
wait_for() {
  local n=$(($1 * 2))
  shift
  while [ $n -gt 0 ]; do
    "$@" && return 0
    sleep 0.5
    n=$((n - 1))
  done
  return 1
}

log "debian $(cat /etc/debian_version), kernel $(uname -r), PID 1 $(cat /proc/1/comm), up $(now) s"
echo "$(cat /proc/1/comm)" >$out/pid1
[ "$(cat /proc/1/comm)" = systemd ] || { check pid1 1 "PID 1 is systemd (it is $(cat /proc/1/comm))"; finish 1; }

# --- the display: vkms, built against the kernel's headers on the host -----------------------
kdir=/lib/modules/$(uname -r)/updates
mkdir -p "$kdir" && cp $in/vkms.ko "$kdir/" && depmod -a
modprobe vkms || { check vkms 1 "modprobe vkms"; finish 1; }
udevadm settle
dri=
for d in /sys/kernel/debug/dri/*; do
  [ "$(cut -d' ' -f1 "$d/name" 2>/dev/null)" = vkms ] && dri=$d && break
done
[ -e /dev/dri/card0 ] && [ -n "$dri" ] || { check vkms 1 "vkms gives /dev/dri/card0 and its debugfs state"; finish 1; }
kms_state() { cat "$dri/state" >"$out/kms-state-$1.txt"; }
kms_state before

# --- what the system holds before the package: the purge check compares against it ----------
# Every path on the root file system but the ones that change by themselves while a system
# runs (logs, apt's and dpkg's own records, caches, the test's folder).
snapshot() {
  find / -xdev \( -path /vboard -o -path /var/log -o -path /var/cache -o -path /var/lib/apt \
    -o -path /var/lib/dpkg -o -path /var/tmp -o -path /lib/modules -o -path /root \) -prune \
    -o -print | sort
}
# dpkg syncs every file it unpacks, which the emulated disk makes slow; the root is thrown away
# after the run (snapshot=on).
echo force-unsafe-io >/etc/dpkg/dpkg.cfg.d/vboard-unsafe-io
# Two users: "agent", who will join group talkface, and "stranger", who will not.
useradd -M -s /bin/sh agent && useradd -M -s /bin/sh stranger
t=$(now)
snapshot >$out/files-before.txt
log "$(wc -l <$out/files-before.txt) paths on / before the package ($(since "$t") s)"

# --- install the .deb as a user would --------------------------------------------------------
t=$(now)
apt-get install -y $in/talkface.deb >$out/apt-install.txt 2>&1
check install $? "apt-get install ./talkface.deb, offline ($(since "$t") s; apt-install.txt)"
check enabled "$([ "$(systemctl is-enabled talkface.service 2>&1)" = enabled ]; echo $?)" \
  "the package enabled talkface.service ($(systemctl is-enabled talkface.service 2>&1))"
check user "$(id talkface >/dev/null 2>&1; echo $?)" "the package made the user talkface ($(id talkface 2>&1))"

# TCG draws about a frame a second, ten times slower than a board: the watchdog gets longer, as
# on the other boards, and so does the start (the face loads before READY=1).
mkdir -p /etc/systemd/system/talkface.service.d
cat >/etc/systemd/system/talkface.service.d/vboard.conf <<CONF
[Service]
WatchdogSec=${VBOARD_WATCHDOG_S}s
TimeoutStartSec=${VBOARD_START_S}s
CONF
systemctl daemon-reload

# --- the unit comes up and draws --------------------------------------------------------------
t=$(now)
systemctl start talkface.service
rc=$?
check start $rc "systemctl start talkface: READY=1 after $(since "$t") s ($(prop ActiveState)/$(prop SubState))"
# A kiosk that did not come up has no socket to try nor a watchdog to prove: on to the purge,
# which is checked whatever happened before.
if [ $rc -eq 0 ]; then
pid=$(prop MainPID)
check running "$([ "$(ps -o user= -p "$pid")" = talkface ]; echo $?)" \
  "the kiosk (pid $pid) runs as $(ps -o user= -p "$pid" 2>&1), not as root"
sleep 2
kms_state running

# --- the control socket: group talkface may, others may not ----------------------------------
sock=/run/talkface/control.sock
st=$(stat -c '%a %U %G' /run/talkface 2>&1)
check rundir "$([ "$st" = "750 talkface talkface" ]; echo $?)" "/run/talkface is 750 talkface talkface ($st)"
st=$(stat -c '%a %U %G %F' $sock 2>&1)
check socket "$([ "$st" = "660 talkface talkface socket" ]; echo $?)" "$sock is a 660 talkface talkface socket ($st)"
adduser --quiet agent talkface
t=$(now)
runuser -u agent -- talkface say --wait "Hello, I am the agent." >$out/agent-say.txt 2>&1 &
say=$!
# While it speaks, vkms's state every half second (at least 8 times, at most 40): a kiosk that
# draws flips between its framebuffers (check_board.py wants more than one of them shown). The
# samples go on until `say --wait` returns, as on a loaded host the speech may begin seconds late.
sleep 1
i=0
while [ $i -lt 40 ] && { [ $i -lt 8 ] || kill -0 $say 2>/dev/null; }; do
  i=$((i + 1))
  kms_state speaking-$i
  sleep 0.5
done
wait $say
rc=$?
check member-say $rc "agent (in group talkface): talkface say --wait: exit $rc after $(since "$t") s ($(tr '\n' ' ' <$out/agent-say.txt))"
uid=$(id -u agent)
journalctl -u talkface -b --no-pager >$out/talkface-journal.txt 2>&1
check peercred "$(grep -q "connected: uid $uid " $out/talkface-journal.txt; echo $?)" \
  "the kiosk logged the agent's connection with its uid $uid (SO_PEERCRED)"
runuser -u stranger -- talkface say "Let me in." >$out/stranger-say.txt 2>&1
rc=$?
check stranger-refused "$([ $rc -eq 7 ] && grep -q 'Permission denied' $out/stranger-say.txt; echo $?)" \
  "stranger (not in group talkface): talkface say: exit $rc, $(tr '\n' ' ' <$out/stranger-say.txt)"

# --- the watchdog: a kiosk stopped with SIGSTOP is killed and restarted ----------------------
restarts=$(prop NRestarts)
t=$(now)
kill -STOP "$pid"
log "kiosk $pid stopped with SIGSTOP at $(now) s; watchdog ${VBOARD_WATCHDOG_S} s"
restarted() {
  local p
  p=$(prop MainPID)
  [ "$p" != 0 ] && [ "$p" != "$pid" ] && [ "$(prop ActiveState)" = active ] && [ "$(prop SubState)" = running ]
}
wait_for $((VBOARD_WATCHDOG_S * 2 + VBOARD_START_S)) restarted
rc=$?
journalctl -u talkface -b --no-pager >$out/talkface-journal.txt 2>&1
check watchdog-restart $rc "stopped kiosk $pid replaced by $(prop MainPID), $(prop ActiveState)/$(prop SubState), after $(since "$t") s, NRestarts $restarts -> $(prop NRestarts)"
check watchdog-timeout "$(grep -q 'Watchdog timeout' $out/talkface-journal.txt; echo $?)" \
  "systemd logged the watchdog's timeout ($(grep -m1 -o 'Watchdog timeout.*' $out/talkface-journal.txt))"
kms_state restarted
fi
journalctl -u talkface -b --no-pager >$out/talkface-journal.txt 2>&1

# --- apt-get purge leaves nothing behind ------------------------------------------------------
# The test's own drop-in and group membership are the administrator's, not the package's: undone
# first, as an administrator would.
rm -rf /etc/systemd/system/talkface.service.d
systemctl daemon-reload
t=$(now)
apt-get purge -y talkface >$out/apt-purge.txt 2>&1
check purge $? "apt-get purge -y talkface ($(since "$t") s; apt-purge.txt)"
check purged-status "$(! dpkg-query -W -f='${db:Status-Status}' talkface 2>/dev/null | grep -qv not-installed; echo $?)" \
  "dpkg knows talkface no more ($(dpkg-query -W -f='${db:Status-Status}' talkface 2>&1))"
check unit-gone "$([ -z "$(systemctl list-unit-files --no-legend talkface.service 2>/dev/null)" ] &&
  ! systemctl is-active -q talkface.service; echo $?)" \
  "systemd has no talkface.service any more ($(systemctl list-unit-files --no-legend talkface.service 2>&1 | tr -s ' '))"
check process-gone "$(! pgrep -u talkface >/dev/null 2>&1 && ! pgrep -x talkface >/dev/null; echo $?)" \
  "no talkface process is left"
left=$(grep -l talkface /etc/passwd /etc/group /etc/shadow /etc/gshadow 2>/dev/null | tr '\n' ' ')
check account-gone "$([ -z "$left" ]; echo $?)" "no user or group talkface is left (${left:-passwd, group, shadow, gshadow clean})"
snapshot >$out/files-after.txt
comm -13 $out/files-before.txt $out/files-after.txt >$out/files-left.txt
# The gpio group may stay (postrm: other programs may rely on it) and is not a file; udev's
# own state under /run is not on this file system.
check files-gone "$([ ! -s $out/files-left.txt ]; echo $?)" \
  "no path the package made is left ($(wc -l <$out/files-left.txt) new: $(head -n 5 $out/files-left.txt | tr '\n' ' '))"
check rundir-gone "$([ ! -e /run/talkface ]; echo $?)" "/run/talkface is gone"

log "$fails failed checks"
finish $([ $fails -eq 0 ] && echo 0 || echo 1)
