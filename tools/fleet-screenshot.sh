#!/usr/bin/env bash
# docs/screenshots/editor-fleet.png: Robot > Play on Several Robots… after the wave played on two
# kme-servers (ideal backend) at one agreed moment: the schedule, each start and the skew. The
# editor test that plays it (OnlineTest::playOnSeveralRobotsStartsThemTogether) takes the picture,
# on a real X server (Xvfb) rather than offscreen.
#   xvfb-run -a -s "-screen 0 1280x800x24" tools/fleet-screenshot.sh [BUILD_DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build}"
[ -n "${DISPLAY:-}" ] || { echo "run me under xvfb-run (see the top of this file)" >&2; exit 2; }
home="$(mktemp -d)"
trap 'rm -rf "$home"' EXIT
(cd "$BUILD/editor" && HOME="$home" QT_QPA_PLATFORM=xcb KME_FLEET_SCREENSHOT="$ROOT/docs/screenshots/editor-fleet.png" \
  "$BUILD/bin/editor_test" playOnSeveralRobotsStartsThemTogether > /dev/null 2>&1)
echo "wrote $ROOT/docs/screenshots/editor-fleet.png"
