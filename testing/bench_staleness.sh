#!/usr/bin/env bash
# Benchmarks that match the code: every section of docs/benchmarks.md (and docs/standups.md) is
# listed in bench/measures.txt with the paths it measures, and the commit the section records
# ("- commit: `abc…`", written by the benchmark) holds the last change to those paths; else the
# figures describe older code: re-run it (tools/bench.sh TARGET) and commit its section.
#   usage: bench_staleness.sh SOURCE_DIR
set -u
src=$1
measures="$src/bench/measures.txt"
status=0
fail() { echo "bench_staleness: $*"; status=1; }

# the sections the docs hold, and those listed
listed=$(sed -e 's/#.*//' "$measures" | awk 'NF { print $1 }' | sort)
present=$(for f in docs/benchmarks.md docs/standups.md; do sed -n 's/^<!-- bench:\([a-z0-9-]*\):begin -->$/\1/p' "$src/$f"; done | sort)
for name in $(comm -23 <(echo "$present") <(echo "$listed")); do fail "section $name is not in bench/measures.txt (say what it measures)"; done
for name in $(comm -13 <(echo "$present") <(echo "$listed")); do fail "bench/measures.txt lists $name, which no docs file has"; done

if ! git -C "$src" rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  echo "bench_staleness: not a git work tree: the sections' commits cannot be compared with the code (listing checked)"
  exit $status
fi
if [ "$(git -C "$src" rev-parse --is-shallow-repository)" = true ]; then
  echo "bench_staleness: a shallow clone: the sections' commits may be outside its history (listing checked)"
  exit $status
fi

while read -r name file paths; do
  [ -n "$name" ] || continue
  section=$(sed -n "/^<!-- bench:$name:begin -->\$/,/^<!-- bench:$name:end -->\$/p" "$src/$file")
  recorded=$(sed -n 's/^- commit: `\([0-9a-f]*\)`.*/\1/p' <<< "$section" | head -1)
  # shellcheck disable=SC2086 # paths are pathspecs, split on purpose
  for p in $paths; do
    [ -n "$(git -C "$src" ls-files -- "$p" | head -1)" ] || fail "$name: bench/measures.txt names $p, which holds no tracked file"
  done
  # shellcheck disable=SC2086
  last=$(git -C "$src" log -1 --format=%H -- $paths)
  if [ -z "$recorded" ]; then
    fail "$name ($file) records no commit: re-run it (tools/bench.sh) so it names the code it measured"
    continue
  fi
  full=$(git -C "$src" rev-parse --verify --quiet "$recorded^{commit}") || { fail "$name: its commit $recorded is not in this history"; continue; }
  if [ -n "$last" ] && ! git -C "$src" merge-base --is-ancestor "$last" "$full"; then
    fail "$name ($file) measured ${recorded}, older than the last change to what it measures ($(git -C "$src" log -1 --format='%h %s' "$last" | cut -c1-90)): re-run it"
  fi
done < <(sed -e 's/#.*//' "$measures" | awk 'NF')
[ $status -eq 0 ] && echo "bench_staleness: every section measured the code as it is"
exit $status
