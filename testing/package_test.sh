#!/bin/bash
# The installed package, as a user gets it: cmake --install into a prefix, moved elsewhere (the
# programs find their data beside themselves), then examples/controller and a program of the
# user's own built against it with find_package(kme) (docs/package.md).
#   package_test.sh BUILD_DIR SOURCE_DIR [core]   (core: also the kme::core consumer)
set -euo pipefail
build=$1 src=$2 core=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# install, then move the prefix: nothing may point into the build tree or the first prefix
cmake --install "$build" --prefix "$work/first" > "$work/install.log"
mv "$work/first" "$work/prefix"
prefix=$work/prefix
"$prefix/bin/kme" robots > "$work/robots.txt"
grep -q "nao-rc" "$work/robots.txt" || { echo "installed kme lists no bundled robot:"; cat "$work/robots.txt"; exit 1; }
"$prefix/bin/kme" info "$prefix/share/kme/motions/wave.kmotion" > /dev/null

# the example controller: find_package(kme), kme::executor (C++17, its options from the package)
cmake -S "$src/examples/controller" -B "$work/controller" -DCMAKE_PREFIX_PATH="$prefix" > "$work/controller.log"
cmake --build "$work/controller" > "$work/controller-build.log"
grep -q -- "-ffp-contract=off" "$work/controller/CMakeFiles/kme-example-controller.dir/flags.make" ||
  { echo "kme::executor did not bring -ffp-contract=off"; exit 1; }
"$prefix/bin/kme" convert "$prefix/share/kme/motions/wave.kmotion" "$work/wave.kme" 2> /dev/null
"$work/controller/kme-example-controller" "$work/wave.kme" 1.0 > "$work/controller.out"
grep -q "^finished after" "$work/controller.out" || { cat "$work/controller.out"; exit 1; }

# a program of the user's own on kme::core (reads, compiles and plays a bundled motion)
if [ "$core" = core ]; then
  cmake -S "$src/testing/package" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" > "$work/consumer.log"
  cmake --build "$work/consumer" > "$work/consumer-build.log" || { cat "$work/consumer-build.log"; exit 1; }
  "$work/consumer/kme-package-consumer"
fi
echo "package: installed, moved, and used by find_package(kme)"
