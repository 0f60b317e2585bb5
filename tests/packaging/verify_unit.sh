#!/bin/sh
# verify_unit.sh UNIT BINARY: `systemd-analyze verify` on a copy of the kiosk's unit whose
# ExecStart runs BINARY (this build's talkface; the installed path does not exist here). Any
# message fails: systemd skips a line it cannot parse with only a warning, so a misspelt
# Type=notify or WatchdogSec would otherwise leave a kiosk without its watchdog unnoticed.
set -eu
unit=$1 bin=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed "s|^ExecStart=/usr/bin/talkface |ExecStart=$bin |" "$unit" >"$tmp/talkface.service"
grep -q "^ExecStart=$bin " "$tmp/talkface.service" || { echo "$unit: no 'ExecStart=/usr/bin/talkface ...' line"; exit 1; }
if ! out=$(systemd-analyze verify "$tmp/talkface.service" 2>&1) || [ -n "$out" ]; then
  echo "$unit: systemd-analyze verify:"
  echo "$out"
  exit 1
fi
echo "$unit: systemd-analyze verify: clean"
