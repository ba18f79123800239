# Shared by tools/demo.sh and tools/test.sh: install what is missing, then build.
set -euo pipefail

KME_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
KME_BUILD="${KME_BUILD:-$KME_ROOT/build}"
KME_CMAKE_ARGS=()  # more cache settings for build_all (tools/test.sh --sanitize adds -DKME_SANITIZE=ON)

log() { printf '\033[1mkme:\033[0m %s\n' "$*" >&2; }

# install the Debian packages of tools/debian-packages.txt that are not installed yet
ensure_packages() {
  local wanted missing=()
  mapfile -t wanted < <(grep -v '^\s*#' "$KME_ROOT/tools/debian-packages.txt" | sed '/^\s*$/d')
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  log "installing Debian packages: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# configure and build everything into $KME_BUILD
build_all() {
  log "building in $KME_BUILD"
  cmake -S "$KME_ROOT" -B "$KME_BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${KME_CMAKE_ARGS[@]}" >/dev/null
  cmake --build "$KME_BUILD" -j"$(nproc 2>/dev/null || echo 2)"
}
