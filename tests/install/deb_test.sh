#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# usage: deb_test.sh BUILD_DIR VERSION
# The Debian package on a machine with only its runtime dependencies:
#   1. `cpack -G DEB` in BUILD_DIR (after the build) writes fbsched_VERSION_ARCH.deb;
#   2. a Debian bookworm minbase root (debootstrap, cached: see below) is copied
#      to a scratch directory; in a chroot there, apt-get installs the packages that
#      the .deb's Depends names, and `dpkg -i fbsched_*.deb` installs it (no -dev
#      package, no compiler may appear);
#   3. in the chroot, with no source tree and no FBSCHED_DATA_DIR: `fbsched --version`,
#      `fbsched simulate` of the shipped paper scenario, and `fbsched-launch` of the
#      shipped lockstep deployment paper-mixed.yaml (Fast DDS and Cyclone DDS processes)
#      in a private network namespace with only its own lo up, so no DDS traffic can
#      reach the host's interfaces or other tests. The distributed run must write the
#      same trace CSV bytes as `fbsched simulate` with the same run parameters.
# Every mount is undone on exit, whatever happens.
#
# Needs root (chroot, mount, unshare) and debootstrap; exits 77 (ctest: skipped) with
# the reason otherwise. The minbase root, apt's lists and downloaded packages are cached in
# FBSCHED_DEB_CACHE (default /var/cache/fbsched-deb-test); the first run fetches them
# from the Debian mirror of /etc/apt/sources.list* (FBSCHED_DEB_MIRROR overrides).
set -euo pipefail
build=$1 version=$2
skip() { echo "SKIPPED: $*"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }
t_start=$SECONDS
stamp() { echo "[$((SECONDS - t_start)) s] $*"; }

[ "$(id -u)" -eq 0 ] || skip "needs root (debootstrap, chroot, mount, unshare); run as root to test the .deb"
for tool in debootstrap chroot unshare mount umount ip cpack dpkg-deb dpkg-shlibdeps; do
  command -v "$tool" > /dev/null || skip "'$tool' not found (scripts/install-deps.sh installs debootstrap, dpkg-dev, iproute2)"
done

cache=${FBSCHED_DEB_CACHE:-/var/cache/fbsched-deb-test}
suite=bookworm
mirror=${FBSCHED_DEB_MIRROR:-}
if [ -z "$mirror" ]; then
  # The first Debian archive (not -security) this machine's apt uses.
  mirror=$(cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources 2> /dev/null |
    grep -oE 'https?://[^ ]*/debian/?( |$)' | grep -v security | head -n1 | tr -d ' ' || true)
  mirror=${mirror:-http://deb.debian.org/debian}
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/fbsched-deb.XXXXXX")
root=$tmp/root
mounts=()
cleanup() {
  local rc=$? m
  stamp "cleaning up"
  for ((i = ${#mounts[@]} - 1; i >= 0; i--)); do
    m=${mounts[i]}
    umount "$m" 2> /dev/null || umount -l "$m" 2> /dev/null || echo "deb_test: could not unmount $m" >&2
  done
  stamp "unmounted; removing $tmp"
  # Only remove the scratch root once nothing is mounted in it.
  if grep -q " $tmp/" /proc/self/mounts; then
    echo "deb_test: mounts left under $tmp; not removing it" >&2
  else
    rm -rf "$tmp"
  fi
  stamp "cleaned up"
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM
bind() {  # bind SRC DST [ro]
  mkdir -p "$2"
  mount --bind "$1" "$2"
  mounts+=("$2")
  if [ "${3:-}" = ro ]; then mount -o remount,bind,ro "$2"; fi
}

# 1. The package.
stamp "cpack -G DEB in $build"
rm -f "$build"/packages/fbsched_*.deb "$build"/packages/fbsched-dev_*.deb
(cd "$build" && cpack -G DEB > "$tmp/cpack.log" 2>&1) || { cat "$tmp/cpack.log"; fail "cpack -G DEB"; }
arch=$(dpkg --print-architecture)
deb=$build/packages/fbsched_${version}_${arch}.deb
dev=$build/packages/fbsched-dev_${version}_${arch}.deb
[ -f "$deb" ] || { cat "$tmp/cpack.log"; fail "no $deb"; }
[ -f "$dev" ] || fail "no $dev"
info=$(dpkg-deb --field "$deb" Package Version Architecture Maintainer Depends)
echo "$info"
grep -qx "Package: fbsched" <<< "$info" || fail "package name"
grep -qx "Version: $version" <<< "$info" || fail "package version is not $version"
depends=$(dpkg-deb --field "$deb" Depends)
for lib in libfastrtps libfastcdr libddsc libyaml-cpp libfuzzylite libstdc++6 libc6; do
  grep -q "$lib" <<< "$depends" || fail "Depends lacks $lib: $depends"
done
grep -q -- "-dev" <<< "$depends" && fail "the runtime package depends on a -dev package: $depends"
files=$(dpkg-deb --contents "$deb" | awk '{print $6}')
for f in ./usr/bin/fbsched ./usr/bin/fbsched-launch ./usr/bin/fbsched-plant ./usr/bin/fbsched-executor \
         ./usr/bin/fbsched-scheduler ./usr/bin/fbsched-logger ./usr/share/fbsched/data/fuzzy/paper.fll \
         ./usr/share/fbsched/deploy/paper-mixed.yaml ./usr/share/doc/fbsched/LICENSE; do
  grep -qx -- "$f" <<< "$files" || fail "$deb lacks $f"
done
grep -q '^./usr/include/' <<< "$files" && fail "headers in the runtime package"
dev_files=$(dpkg-deb --contents "$dev" | awk '{print $6}')
for f in ./usr/lib/cmake/fbsched/fbschedConfig.cmake ./usr/lib/pkgconfig/fbsched.pc ./usr/include/fbsched/version.hpp; do
  grep -qx -- "$f" <<< "$dev_files" || fail "$dev lacks $f"
done
grep -q '^./usr/bin/' <<< "$dev_files" && fail "programs in the dev package"
stamp "built $(basename "$deb") ($(du -k "$deb" | cut -f1) KiB) and $(basename "$dev")"

# 2. A minbase bookworm root, from the cache (one debootstrap per cache, under a lock).
mkdir -p "$cache/archives/partial"
tarball=$cache/$suite-minbase.tar
(
  flock 9
  if [ ! -s "$tarball" ]; then
    stamp "debootstrap --variant=minbase $suite from $mirror (cached in $cache afterwards)"
    boot=$cache/bootstrap.tmp
    rm -rf "$boot"
    debootstrap --variant=minbase "$suite" "$boot" "$mirror" > "$cache/debootstrap.log" 2>&1 ||
      { tail -20 "$cache/debootstrap.log"; fail "debootstrap (log: $cache/debootstrap.log)"; }
    rm -f "$boot"/var/cache/apt/archives/*.deb
    tar -C "$boot" -cf "$tarball.tmp" . && mv "$tarball.tmp" "$tarball"
    rm -rf "$boot"
  fi
) 9> "$cache/lock"
stamp "scratch root from $tarball"
# On a tmpfs: unpacking and removing 200 MB of small files on a busy disk took 30 s.
mkdir -p "$root"
mount -t tmpfs -o size=1536m,mode=755 tmpfs "$root"
mounts+=("$root")
tar -C "$root" -xf "$tarball"
cp /etc/resolv.conf "$root/etc/resolv.conf" 2> /dev/null || true
echo "deb $mirror $suite main" > "$root/etc/apt/sources.list"
rm -f "$root"/etc/apt/sources.list.d/*
mkdir -p "$root/proc" "$root/dev/shm" "$root/tmp"
mount -t proc proc "$root/proc"
mounts+=("$root/proc")
mount -t tmpfs -o size=64m,mode=1777 tmpfs "$root/dev/shm"
mounts+=("$root/dev/shm")
for d in null zero random urandom; do
  [ -c "$root/dev/$d" ] || { rm -f "$root/dev/$d"; touch "$root/dev/$d"; bind "/dev/$d" "$root/dev/$d"; }
done
bind "$cache/archives" "$root/var/cache/apt/archives"
mkdir -p "$cache/lists/partial"
bind "$cache/lists" "$root/var/lib/apt/lists"
cp "$deb" "$root/tmp/"
in_root() { chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LANG=C.UTF-8 "$@"; }

# Only the runtime dependencies: apt installs the packages the Depends field names
# (no recommends), then `dpkg -i` installs fbsched itself.
needs=$(sed -E 's/\([^)]*\)//g; s/\|[^,]*//g; s/,/ /g' <<< "$depends")
stamp "apt-get install $needs; dpkg -i $(basename "$deb") in the chroot"
in_root dpkg-query -W -f '${Package}\n' | sort > "$tmp/before.txt"
in_root apt-get update -qq > "$tmp/apt.log" 2>&1 || { cat "$tmp/apt.log"; fail "apt-get update in the chroot"; }
# shellcheck disable=SC2086 # $needs is a list of package names
in_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $needs \
  >> "$tmp/apt.log" 2>&1 || { tail -30 "$tmp/apt.log"; fail "apt-get install of the Depends"; }
in_root dpkg -i "/tmp/$(basename "$deb")" >> "$tmp/apt.log" 2>&1 || { tail -30 "$tmp/apt.log"; fail "dpkg -i"; }
in_root apt-get check -qq >> "$tmp/apt.log" 2>&1 || { tail -30 "$tmp/apt.log"; fail "apt-get check after dpkg -i"; }
in_root dpkg-query -W -f '${Package}\n' | sort > "$tmp/after.txt"
added=$(comm -13 "$tmp/before.txt" "$tmp/after.txt" | tr '\n' ' ')
echo "apt added: $added"
for p in $added; do
  case $p in
    *-dev | gcc* | g++* | cpp* | cmake*) fail "installing fbsched pulled '$p'";;
  esac
done
in_root dpkg-query -W -f '${Status}\n' fbsched | grep -qx "install ok installed" || fail "fbsched not installed"

# 3. The commands, from / in the chroot: no source tree, no FBSCHED_DATA_DIR.
stamp "fbsched in the chroot"
[ ! -e "$root$(cd "$build" && pwd)" ] || fail "the build tree is visible in the chroot"
out=$(in_root fbsched --version) || fail "fbsched --version: $out"
echo "$out"
grep -qx "fbsched (fbsched) $version" <<< "$out" || fail "fbsched --version"
in_root fbsched-launch --version | grep -qx "fbsched-launch (fbsched) $version" || fail "fbsched-launch --version"
run="--policy ffs --noise 0.1 --seed 1"
# shellcheck disable=SC2086 # $run is a list of options
in_root sh -c "cd /tmp && fbsched simulate /usr/share/fbsched/deploy/scenarios/paper.yaml $run --quiet --out sim" \
  > "$tmp/simulate.log" 2>&1 || { cat "$tmp/simulate.log"; fail "fbsched simulate in the chroot"; }
[ -s "$root/tmp/sim/summary.json" ] || fail "fbsched simulate wrote no summary.json"
csvs=$(cd "$root/tmp/sim" && ls ./*.csv)
[ -n "$csvs" ] || fail "fbsched simulate wrote no CSV"

stamp "fbsched-launch paper-mixed.yaml in the chroot, private network namespace"
# The deployment's run block is ffs, noise 0.1, seed 1, like $run above.
grep -q 'policy: ffs' "$root/usr/share/fbsched/deploy/paper-mixed.yaml" || fail "paper-mixed.yaml is no longer ffs"
unshare --net sh -c "ip link set lo up && exec chroot '$root' /usr/bin/env -i PATH=/usr/bin:/bin HOME=/root \
  TERM=dumb sh -c 'cd /tmp && timeout -s KILL 120 fbsched-launch /usr/share/fbsched/deploy/paper-mixed.yaml --out launch'" \
  > "$tmp/launch.log" 2>&1 || { tail -40 "$tmp/launch.log"; for l in "$root"/tmp/launch/logs/*.log; do
    echo "--- $l"; tail -15 "$l"; done; fail "fbsched-launch in the chroot"; }
tail -12 "$tmp/launch.log"
for f in $csvs; do
  cmp "$root/tmp/sim/$f" "$root/tmp/launch/$f" || fail "$f: the distributed run differs from fbsched simulate"
done
stamp "PASS: the installed package simulates and launches; $(wc -w <<< "$csvs") CSV files identical"
