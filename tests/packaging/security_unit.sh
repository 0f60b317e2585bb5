#!/bin/sh
# security_unit.sh UNIT BINARY MAX: `systemd-analyze security --offline=yes` on a copy of the
# kiosk's unit whose ExecStart runs BINARY, failing when the overall exposure is above MAX
# (issue 16: at most 3.0). --offline reads the unit file alone, so no systemd need run as PID 1.
# The figure is read from the summary line, not from the exit status: --threshold also fails on
# the offline verification's own findings, whatever the score.
set -eu
unit=$1 bin=$2 max=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed "s|^ExecStart=/usr/bin/talkface |ExecStart=$bin |" "$unit" >"$tmp/talkface.service"
out=$(systemd-analyze security --offline=yes --no-pager "$tmp/talkface.service" 2>&1) || true
line=$(printf '%s\n' "$out" | grep 'Overall exposure level' || true)
score=$(printf '%s\n' "$line" | sed -n 's/.*: \([0-9][0-9]*\.[0-9]\).*/\1/p')
if [ -z "$score" ]; then
  echo "$unit: systemd-analyze security printed no overall exposure level:"
  printf '%s\n' "$out"
  exit 1
fi
if ! awk -v s="$score" -v m="$max" 'BEGIN { exit !(s <= m) }'; then
  echo "$unit: systemd-analyze security rates it $score, above $max; what counts against it:"
  printf '%s\n' "$out" | grep '✗' || true
  exit 1
fi
echo "$unit: systemd-analyze security: $score (at most $max)"
