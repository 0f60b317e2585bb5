#!/bin/bash
# Installs a talkface .deb on a clean Debian 12 system and checks that it works there: apt pulls
# every package it needs from nothing but a minbase root, the maintainer scripts create the
# kiosk's user and enable its unit, the installed binary speaks and renders with the pulled
# Mesa (GLES2 on llvmpipe), and removing and purging cleans up.
#
#   bash packaging/test-install.sh arm64 build/arm64/talkface_0.1.0_arm64.deb [WORK_DIR]
#   bash packaging/test-install.sh amd64 build/pkg/talkface_0.1.0_amd64.deb [WORK_DIR]
#
# Runs as root. arm64 on an amd64 machine: `debootstrap --foreign`, then the second stage and
# everything inside the root through `proot -0 -q qemu-aarch64-static` (no binfmt_misc needed);
# amd64: the same stages natively with chroot. Every step runs in a private mount namespace, so
# that mounts made inside the root (debootstrap mounts /proc) never reach the machine.
# The debootstrapped base is kept as WORK_DIR/base-bookworm-ARCH.tar.gz (default WORK_DIR:
# /tmp/talkface-test-install) and reused by later runs: delete it to start from a new one.
# TALKFACE_REFERENCE: the native build's talkface whose `track` output the installed one must
# match byte for byte (default: build/release/firmware_app/talkface).
# Host packages: debootstrap, and for arm64 proot and qemu-user-static (scripts/cross-packages.txt,
# [host]; scripts/install-cross.sh installs them).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")

arch=${1:-}
deb=${2:-}
work=${3:-${TMPDIR:-/tmp}/talkface-test-install}
suite=bookworm
reference=${TALKFACE_REFERENCE:-$repo/build/release/firmware_app/talkface}

die() { echo "test-install: FAIL: $*" >&2; exit 1; }
say() { echo "test-install: $*"; }

[ -n "$arch" ] && [ -n "$deb" ] || die "usage: bash packaging/test-install.sh arm64|amd64 PATH.deb [WORK_DIR]"
[ -f "$deb" ] || die "no package $deb"
[ "$(id -u)" -eq 0 ] || die "must run as root (debootstrap, chroot, mount namespaces)"
deb=$(cd "$(dirname "$deb")" && pwd)/$(basename "$deb")
deb_arch=$(dpkg-deb -f "$deb" Architecture)
[ "$deb_arch" = "$arch" ] || die "$deb is for $deb_arch, not $arch"
[ -x "$reference" ] || die "no reference binary $reference (build the release preset or set TALKFACE_REFERENCE)"

host_arch=$(dpkg --print-architecture)
need() { # need COMMAND PACKAGE
  command -v "$1" >/dev/null || die "$1 is missing on this machine: apt-get install $2"
}
need debootstrap debootstrap
need unshare util-linux
case $arch in
  "$host_arch") foreign=0 ;;
  arm64) foreign=1; qemu=qemu-aarch64-static
    [ "$host_arch" = amd64 ] || die "arm64 roots are run from an amd64 machine (its seccomp filter)"
    need proot proot
    need python3 python3
    need "$qemu" qemu-user-static ;;
  *) die "unknown architecture '$arch' (arm64, or this machine's $host_arch)" ;;
esac

# The mirror and the security archive: the machine's own apt sources (deb822 or one-line).
sources_uri() { # sources_uri SUITE-PATTERN
  local f=/etc/apt/sources.list.d/debian.sources
  if [ -f "$f" ]; then
    awk -v pat="$1" '/^URIs:/{u=$2} /^Suites:/{for(i=2;i<=NF;i++) if($i ~ pat){print u; exit}}' "$f"
  elif [ -f /etc/apt/sources.list ]; then
    awk -v pat="$1" '$1=="deb" && $3 ~ pat {print $2; exit}' /etc/apt/sources.list
  fi
}
mirror=${TALKFACE_MIRROR:-$(sources_uri "^$suite\$")}
mirror=${mirror:-http://deb.debian.org/debian}
security=$(sources_uri "^$suite-security\$")
security=${security:-http://deb.debian.org/debian-security}

mkdir -p "$work/logs"
work=$(cd "$work" && pwd)
root=$work/root-$arch
base=$work/base-$suite-$arch.tar.gz
logs=$work/logs

# Timings, printed at the end and when a step fails.
timings=()
current=""
t0=0
begin() { current=$1; t0=$(date +%s.%N); say "== $1"; }
end() {
  local dt
  dt=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b - a}')
  timings+=("$(printf '%-44s %8s s' "$current" "$dt")")
  current=""
}
summary() {
  local t
  say "timings:"
  for t in "${timings[@]}"; do echo "  $t"; done
}
on_exit() {
  local rc=$?
  if [ "$rc" -ne 0 ]; then
    [ -n "$current" ] && echo "test-install: FAIL in step: $current (logs: $logs)" >&2
    summary >&2
  fi
}
trap on_exit EXIT

# Debian 12's proot (5.1.0) does not translate the paths of statx and faccessat2, which qemu
# passes on for the guest: `ls`, `stat`, `cp` and `[ -x FILE ]` would look at the machine's
# files, not the root's (debootstrap's second stage fails at once). This seccomp filter makes
# both return ENOSYS, so that glibc (the guest's and qemu's) falls back to fstatat and
# faccessat, which proot translates. x86-64 system call numbers: statx 332, faccessat2 439.
no_statx_py='
import ctypes, os, struct, sys
prog = [(0x20, 0, 0, 4), (0x15, 0, 3, 0xC000003E),    # arch != x86-64: allow
        (0x20, 0, 0, 0), (0x15, 2, 0, 332), (0x15, 1, 0, 439),
        (0x06, 0, 0, 0x7FFF0000), (0x06, 0, 0, 0x00050000 | 38)]  # allow; errno ENOSYS
code = ctypes.create_string_buffer(b"".join(struct.pack("HBBI", *i) for i in prog))
class Fprog(ctypes.Structure):
    _fields_ = [("len", ctypes.c_ushort), ("filter", ctypes.c_void_p)]
libc = ctypes.CDLL(None, use_errno=True)
if libc.prctl(22, 2, ctypes.byref(Fprog(len(prog), ctypes.addressof(code))), 0, 0) != 0:
    sys.exit("test-install: seccomp filter: " + os.strerror(ctypes.get_errno()))
os.execvp(sys.argv[1], sys.argv[1:])
'

guest_env=(PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root
           LANG=C.UTF-8 TERM=dumb DEBIAN_FRONTEND=noninteractive)
# in_root [--bare] CMD...: CMD as root inside the test system, in /root. --bare binds none of
# the machine's /dev, /proc and /sys (debootstrap's second stage sets up its own). A command
# that hangs (llvmpipe did under `qemu-aarch64 -L`) fails after $limit seconds (default 3600).
in_root() {
  local bare=0
  if [ "$1" = --bare ]; then bare=1; shift; fi
  local guard=(timeout -k 10 "${limit:-3600}")
  if [ "$foreign" -eq 1 ]; then
    local binds=()
    [ "$bare" -eq 1 ] || binds=(-b /dev -b /proc -b /sys)
    "${guard[@]}" unshare --mount --propagation private -- python3 -c "$no_statx_py" \
      proot -0 -q "$qemu" -r "$root" "${binds[@]}" -w /root \
      /usr/bin/env -i -C /root "${guest_env[@]}" "$@"
  else
    "${guard[@]}" unshare --mount --propagation private -- /bin/sh -c '
      r=$1; bare=$2; shift 2
      if [ "$bare" -eq 0 ]; then
        mount -t proc proc "$r/proc" && mount --rbind /dev "$r/dev" && mount --rbind /sys "$r/sys" || exit 1
      fi
      exec chroot "$r" "$@"' sh "$root" "$bare" /usr/bin/env -i -C /root "${guest_env[@]}" "$@"
  fi
}

# --- 0. The clean base system: debootstrapped once, then unpacked from the cached tarball.
rm -rf "$root"
if [ -f "$base" ]; then
  begin "unpack cached base $(basename "$base")"
  mkdir -p "$root"
  tar -C "$root" --numeric-owner -xzf "$base"
  end
else
  begin "debootstrap --foreign ($arch, minbase, $mirror)"
  debootstrap --foreign --arch="$arch" --variant=minbase "$suite" "$root" "$mirror" \
    >"$logs/debootstrap.log" 2>&1 || { tail -20 "$logs/debootstrap.log"; die "debootstrap (first stage), see $logs/debootstrap.log"; }
  end
  begin "debootstrap --second-stage ($([ "$foreign" -eq 1 ] && echo "proot + $qemu" || echo chroot))"
  in_root --bare /debootstrap/debootstrap --second-stage >"$logs/second-stage.log" 2>&1 ||
    { tail -20 "$logs/second-stage.log"; die "debootstrap --second-stage, see $logs/second-stage.log"; }
  end
  begin "cache the base as $(basename "$base")"
  # A board's apt sources: the release, its updates and the security archive.
  rm -f "$root/etc/apt/sources.list"
  cat >"$root/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $mirror
Suites: $suite $suite-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $security
Suites: $suite-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  rm -rf "$root/var/lib/apt/lists/"* "$root/var/cache/apt/archives/"*.deb
  tar -C "$root" --numeric-owner -czf "$base.part" . && mv "$base.part" "$base"
  end
fi
cp /etc/resolv.conf "$root/etc/resolv.conf"
begin "sanity: the root runs $arch binaries"
got=$(in_root dpkg --print-architecture) || die "cannot run programs in $root"
[ "$got" = "$arch" ] || die "the root says its architecture is '$got', not $arch"
[ ! -e "$root/usr/bin/talkface" ] || die "the base is not clean: /usr/bin/talkface exists"
in_root dpkg-query -W -f='${Package}\n' | sort >"$logs/packages-before.txt"
say "base system: $(wc -l <"$logs/packages-before.txt") packages"
end

# --- 1. apt installs the package and everything it needs.
begin "apt-get update"
in_root apt-get update >"$logs/apt-update.log" 2>&1 || { tail -20 "$logs/apt-update.log"; die "apt-get update"; }
end
cp "$deb" "$root/root/"
begin "apt-get install ./$(basename "$deb")"
in_root apt-get install -y "./$(basename "$deb")" >"$logs/apt-install.log" 2>&1 ||
  { tail -30 "$logs/apt-install.log"; die "apt-get install ./$(basename "$deb"), see $logs/apt-install.log"; }
end
in_root dpkg-query -W -f='${Package}\n' | sort >"$logs/packages-after.txt"
comm -13 "$logs/packages-before.txt" "$logs/packages-after.txt" | grep -vx talkface >"$logs/pulled.txt" || true
say "apt pulled $(wc -l <"$logs/pulled.txt") packages besides talkface (list: $logs/pulled.txt)"
grep -q 'installed' < <(in_root dpkg-query -W -f='${Status}' talkface) || die "talkface is not installed after apt-get install"
# Every package the control file names (first of alternatives), then the ones the kiosk needs
# at run time whatever the control file says: pulled, or already in the base.
for p in $(dpkg-deb -f "$deb" Depends | tr ',' '\n' | sed 's/|.*//; s/(.*//; s/[[:space:]]//g'); do
  grep -qx "$p" "$logs/packages-after.txt" || die "$p (Depends of the package) is not installed"
done
for p in libegl1 libegl-mesa0 libgles2 libgbm1 libgl1-mesa-dri libdrm2 libhidapi-hidraw0 \
         libgpiod2 libxkbcommon0 libinih1 libfreetype6 libpng16-16 libjpeg62-turbo \
         fonts-dejavu-core xkb-data adduser; do
  if grep -qx "$p" "$logs/pulled.txt"; then say "  pulled:   $p"
  elif grep -qx "$p" "$logs/packages-before.txt"; then say "  in base:  $p"
  else die "$p is not installed: the package does not pull it"
  fi
done

# --- 2. What the maintainer scripts and the package put in place.
begin "maintainer scripts, conffile, unit, udev rules"
unit=/lib/systemd/system/talkface.service
rules=/lib/udev/rules.d/60-talkface.rules
IFS=: read -r _ _ uid _ _ home shell < <(in_root getent passwd talkface) || die "no user talkface"
[ "$uid" -lt 1000 ] || die "talkface has uid $uid: not a system user"
[ "$home" = /var/lib/talkface ] || die "talkface's home is $home, not /var/lib/talkface"
[ "$shell" = /usr/sbin/nologin ] || die "talkface's shell is $shell, not /usr/sbin/nologin"
in_root getent group talkface >/dev/null || die "no group talkface"
say "user talkface: uid $uid, home $home, shell $shell"
[ -f "$root$unit" ] || die "no $unit"
member_of=" $(in_root id -nG talkface) "
# Every group the unit names must exist and hold the user, whatever the order apt configured the
# packages in (video: base-passwd; input, render: udev, a dependency, and the postinst; gpio: the
# postinst).
for g in $(sed -n 's/^SupplementaryGroups=//p' "$root$unit"); do
  in_root getent group "$g" >/dev/null || die "group $g, named by the unit, does not exist after the install"
  case $member_of in *" $g "*) say "  group $g: talkface is a member" ;;
    *) die "group $g exists but talkface is not in it (the unit needs it)" ;; esac
done
conf=/etc/talkface/talkface.conf
in_root dpkg-query -W -f='${Conffiles}\n' talkface | grep -q "^ $conf " || die "$conf is not a conffile"
cmp -s "$root$conf" "$repo/packaging/talkface.conf" || die "$conf differs from packaging/talkface.conf"
[ -f "$root$rules" ] || die "no $rules"
cmp -s "$root$rules" "$repo/packaging/60-talkface.rules" || die "$rules differs from packaging/60-talkface.rules"
wants=/etc/systemd/system/multi-user.target.wants/talkface.service
[ "$(readlink "$root$wants")" = "$unit" ] || die "the unit is not enabled ($wants)"
say "conffile $conf, $unit (enabled), $rules: in place"
if in_root sh -c 'command -v systemd-analyze' >/dev/null; then
  in_root systemd-analyze verify "$unit" || die "systemd-analyze verify $unit"
  say "systemd-analyze verify (in the root): clean"
elif command -v systemd-analyze >/dev/null; then
  # The root has no systemd (minbase), so the machine's systemd-analyze checks the installed
  # unit file. It looks for ExecStart's program on the machine, where it is not: that one
  # message is expected when the program is in the root instead; any other fails the check.
  exec_start=$(sed -n 's/^ExecStart=\([^ ]*\).*/\1/p' "$root$unit")
  [ -x "$root$exec_start" ] || die "the unit's ExecStart program $exec_start is not in the root"
  out=$(systemd-analyze verify "$root$unit" 2>&1 |
        grep -vx "talkface.service: Command $exec_start is not executable: No such file or directory" || true)
  [ -z "$out" ] || { echo "$out"; die "systemd-analyze verify $unit"; }
  say "systemd-analyze verify (the machine's systemd, the root's unit; $exec_start in the root): clean"
else
  say "systemd-analyze: not available here or in the root: check skipped"
fi
end

# --- 3. The installed binary works.
begin "talkface --version / phonemes / track"
in_root talkface --version >"$logs/version.txt" || die "talkface --version"
grep -qx "talkface $(dpkg-deb -f "$deb" Version)" "$logs/version.txt" ||
  die "talkface --version says '$(cat "$logs/version.txt")', the package is $(dpkg-deb -f "$deb" Version)"
in_root talkface phonemes "Hello world" >"$logs/phonemes.txt" || die "talkface phonemes"
"$reference" phonemes "Hello world" >"$logs/phonemes-reference.txt"
cmp "$logs/phonemes.txt" "$logs/phonemes-reference.txt" || die "phonemes differ from $reference's"
in_root talkface track "Hello." --format tsv >"$logs/track.tsv" || die "talkface track"
"$reference" track "Hello." --format tsv >"$logs/track-reference.tsv"
cmp "$logs/track.tsv" "$logs/track-reference.tsv" || die "track output differs from $reference's"
say "$(cat "$logs/version.txt"); phonemes and track ($(wc -l <"$logs/track.tsv") lines) identical to $reference"
end

begin "talkface render 160x120 at 10 fps (gles2)"
rm -f "$root/tmp/h.y4m"
limit=1200 in_root talkface render --text "Hello." --out /tmp/h.y4m --size 160x120 --fps 10 \
  --renderer gles2 --contact-sheet /tmp/h.png >"$logs/render.log" 2>&1 || { cat "$logs/render.log"; die "talkface render (gles2)"; }
end
cat "$logs/render.log"
cp "$root/tmp/h.png" "$logs/render-contact-sheet.png"
grep -q 'face /usr/share/talkface/' "$logs/render.log" || die "render did not use the face in /usr/share/talkface"
grep -q 'llvmpipe' "$logs/render.log" || die "render did not run on Mesa's llvmpipe"
"$reference" render --text "Hello." --out "$logs/h-reference.y4m" --size 160x120 --fps 10 \
  --renderer gles2 >"$logs/render-reference.log" 2>&1 || die "the reference render"
[ "$(head -n1 "$root/tmp/h.y4m")" = "$(head -n1 "$logs/h-reference.y4m")" ] || die "y4m header differs from the reference's"
size=$(stat -c %s "$root/tmp/h.y4m")
[ "$size" -eq "$(stat -c %s "$logs/h-reference.y4m")" ] || die "y4m size $size differs from the reference's"
header=$(head -n1 "$root/tmp/h.y4m" | wc -c)
frame=$((6 + 160 * 120 * 3 / 2)) # "FRAME\n", then 4:2:0 planes
[ $(((size - header) % frame)) -eq 0 ] || die "/tmp/h.y4m is not a whole number of 160x120 frames"
frames=$(((size - header) / frame))
grep -q "wrote $frames frames" "$logs/render.log" || die "/tmp/h.y4m has $frames frames, render said otherwise"
# llvmpipe's vector width differs (128 bits on aarch64, 256 on x86-64): pixels may round apart.
read -r differing maxdiff < <(cmp -l "$root/tmp/h.y4m" "$logs/h-reference.y4m" |
  awk 'function oct(s,  v, i) {for (i = 1; i <= length(s); i++) v = v * 8 + substr(s, i, 1); return v}
       {d = oct($2) - oct($3); if (d < 0) d = -d; if (d > m) m = d; n++} END{print n + 0, m + 0}' || true)
# The face must be there: the first frame's luma spans a range (not one flat colour).
range=$(od -An -v -tu1 -j $(($(head -n1 "$root/tmp/h.y4m" | wc -c) + 6)) -N $((160 * 120)) "$root/tmp/h.y4m" | awk '{for(i=1;i<=NF;i++){if(min==""||$i<min)min=$i; if($i>max)max=$i}} END{print max - min}')
[ "$range" -gt 64 ] || die "the first frame's luma spans only $range levels: no face"
say "render: $frames frames, $size bytes, luma range $range; $differing of $size bytes differ from the native render (at most by $maxdiff)"
[ "$maxdiff" -le 16 ] || die "the render differs from the native one by up to $maxdiff levels"

# --- 4. Remove keeps the conffile and the user; purge removes both.
begin "apt-get remove, then apt-get remove --purge"
echo "# edited by test-install" >>"$root$conf"
in_root apt-get remove -y talkface >"$logs/apt-remove.log" 2>&1 || { tail -20 "$logs/apt-remove.log"; die "apt-get remove talkface"; }
[ ! -e "$root/usr/bin/talkface" ] || die "/usr/bin/talkface is left after remove"
[ ! -e "$root/usr/share/talkface" ] || die "/usr/share/talkface is left after remove"
grep -q 'edited by test-install' "$root$conf" || die "remove did not keep the edited conffile $conf"
in_root getent passwd talkface >/dev/null || die "remove deleted the user talkface (only purge should)"
in_root apt-get remove --purge -y talkface >"$logs/apt-purge.log" 2>&1 || { tail -20 "$logs/apt-purge.log"; die "apt-get remove --purge talkface"; }
[ ! -e "$root$conf" ] || die "$conf is left after purge"
[ ! -e "$root/etc/talkface" ] || die "/etc/talkface is left after purge"
[ ! -e "$root$wants" ] && [ ! -L "$root$wants" ] || die "$wants is left after purge"
[ ! -e "$root/var/lib/talkface" ] || die "/var/lib/talkface is left after purge"
! in_root getent passwd talkface >/dev/null || die "the user talkface is left after purge"
! in_root getent group talkface >/dev/null || die "the group talkface is left after purge"
in_root getent group gpio >/dev/null || die "purge removed the gpio group (postrm keeps it)"
status=$(in_root dpkg-query -W -f='${db:Status-Abbrev}' talkface 2>/dev/null || true)
case $status in ""|"un "*|"pn "*) ;; *) die "dpkg still knows talkface after purge: '$status'" ;; esac
leftover=$(find "$root" -xdev \( -name 'talkface*' -o -name '60-talkface*' \) -not -path "$root/root/*" \
  -not -path "$root/var/lib/dpkg/*" -not -path "$root/var/cache/*" -not -path "$root/var/log/*" -print)
[ -z "$leftover" ] || die "files left after purge: $leftover"
say "remove kept the edited conffile and the user; purge removed conffile, unit link, user, group and state (gpio stays)"
end

summary
say "PASS: $(basename "$deb") on a clean Debian 12 $arch root ($(wc -l <"$logs/pulled.txt") packages pulled)"
