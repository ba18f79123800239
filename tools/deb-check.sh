#!/usr/bin/env bash
# The Debian packages on a bare Debian 12: builds them (cpack -G DEB in BUILD, default build/),
# makes a minimal Debian 12 with debootstrap, installs both packages there with apt (which fetches
# their dependencies and nothing else) and runs them: kme, kme-server on the ideal and sim backends,
# kme play between them, kme compile and the example controller and a kme::core program built
# against the installed CMake package. Needs root (chroot), debootstrap and the Debian mirror;
# about 3 minutes. Not part of the test suite (docs/package.md).
#   tools/deb-check.sh [CHROOT_DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build}"
dir="${1:-/tmp/kme-bare-debian12}"
command -v debootstrap >/dev/null || { echo "deb-check.sh: needs debootstrap (apt install debootstrap)" >&2; exit 2; }
[ "$(id -u)" = 0 ] || { echo "deb-check.sh: needs root (chroot)" >&2; exit 2; }

echo "deb-check.sh: building the packages in $BUILD"
cmake --build "$BUILD" -j2 >/dev/null
(cd "$BUILD" && rm -f ./*.deb && cpack -G DEB >/dev/null)
echo "deb-check.sh: a bare Debian 12 in $dir"
rm -rf "$dir"
debootstrap --variant=minbase bookworm "$dir" http://deb.debian.org/debian >/dev/null
cp "$BUILD"/kme_*.deb "$BUILD"/libkme-dev_*.deb "$dir/tmp/"
cp -r "$ROOT/examples/controller" "$dir/tmp/controller"
cp -r "$ROOT/testing/package" "$dir/tmp/consumer"
cp /etc/resolv.conf "$dir/etc/resolv.conf"
mount -t proc proc "$dir/proc"
trap 'umount "$dir/proc" 2>/dev/null || true' EXIT
chroot "$dir" /bin/bash -euo pipefail -c '
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q >/dev/null
  apt-get install -y -q /tmp/kme_*.deb /tmp/libkme-dev_*.deb >/dev/null
  echo "installed: $(dpkg-query -W -f "\${Package} \${Version}\n" kme libkme-dev | tr "\n" " ")"
  cd /tmp
  kme info /usr/share/kme/motions/wave.kmotion >/dev/null
  for backend in ideal sim; do
    kme-server --backend $backend --port 50700 --port-tries 1 2>/tmp/server.err & pid=$!
    for i in $(seq 50); do kme capture --server :50700 >/dev/null 2>&1 && break; sleep 0.1; done
    kme play /usr/share/kme/motions/wave.kmotion --server :50700 --time-scale 0.3 -q
    kill $pid; wait $pid || true
    echo "kme play on kme-server --backend $backend: ok"
  done
  kme compile /usr/share/kme/motions/wave.kmotion -o /tmp/wave.kmx >/dev/null
  apt-get install -y -q --no-install-recommends cmake g++ make >/dev/null
  cmake -S /tmp/controller -B /tmp/controller/b >/dev/null && cmake --build /tmp/controller/b >/dev/null
  /tmp/controller/b/kme-example-controller /tmp/wave.kmx 1.0 | tail -1
  grep -q -- -ffp-contract=off /tmp/controller/b/CMakeFiles/kme-example-controller.dir/flags.make
  cmake -S /tmp/consumer -B /tmp/consumer/b >/dev/null && cmake --build /tmp/consumer/b >/dev/null
  /tmp/consumer/b/kme-package-consumer | tail -1
'
echo "deb-check.sh: both packages installed and ran on a bare Debian 12"
