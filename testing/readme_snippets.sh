#!/usr/bin/env bash
# Runs the README's shell snippets exactly as printed, from a scratch folder that sees the clone's
# build/bin, data/ and testing/ (so the files they write land there, not in the clone).
#
# Every shell block (```sh, bash, shell, console) of README.md carries a marker on the line before it:
#   <!-- snippet: run -->                        every line must exit 0 (`kme check`, `kme balance`:
#                                                0 or 3, their "found something")
#   <!-- snippet: run with kme-server ARGS -->   the same, against a kme-server started here with
#                                                ARGS on a free port; 127.0.0.1:50000 in the lines
#                                                is that server's address
#   <!-- snippet: not run: REASON -->            shown here with its reason
# A block without a marker fails the test, so no new snippet goes untried.
# usage: readme_snippets.sh SOURCE_DIR BINARY_DIR
set -u
src=$1
bin=$2
readme="$src/README.md"

scratch=$(mktemp -d "${TMPDIR:-/tmp}/kme-readme-XXXXXX")
server_pid=""
cleanup() {
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null && wait "$server_pid" 2>/dev/null
  rm -rf "$scratch"
}
trap cleanup EXIT
mkdir -p "$scratch/build"
ln -s "$bin/bin" "$scratch/build/bin"
ln -s "$src/data" "$scratch/data"
ln -s "$src/testing" "$scratch/testing"
ln -s "$src/tools" "$scratch/tools"

failures=0
blocks=0

# starts kme-server with these arguments on a free port; sets server_pid and port
start_server() {
  local log="$scratch/server.log"
  (cd "$scratch" && exec "$bin/bin/kme-server" "$@" --port $((51000 + RANDOM % 8000)) --port-tries 100) >"$log" 2>&1 &
  server_pid=$!
  for _ in $(seq 100); do
    port=$(sed -n 's/.*listening on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$log" | head -1)
    [ -n "$port" ] && return 0
    kill -0 "$server_pid" 2>/dev/null || break
    sleep 0.1
  done
  echo "FAIL: kme-server $* did not start:"; cat "$log"
  return 1
}

stop_server() {
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null && wait "$server_pid" 2>/dev/null
  server_pid=""
}

# runs one block's lines; $1 = marker, $2 = README line of the block, rest = lines
run_block() {
  local marker=$1 at=$2
  shift 2
  case "$marker" in
    "not run: "*)
      # not run, but every program and file it names must be there
      echo "not run (README.md:$at): ${marker#not run: }"
      local line word
      for line in "$@"; do
        line=${line%%#*}
        for word in $line; do
          case "$word" in
            build/bin/* | data/* | testing/* | tools/* | ./tools/*)
              if [ ! -e "$scratch/$word" ]; then
                echo "FAIL: README.md:$at: '$word' does not exist in a built clone"
                failures=$((failures + 1))
              fi
              ;;
          esac
        done
      done
      return
      ;;
    "run with kme-server "*)
      # shellcheck disable=SC2086
      start_server ${marker#run with kme-server } || { failures=$((failures + 1)); return; }
      ;;
    run) ;;
    *)
      echo "FAIL: README.md:$at: unknown snippet marker '$marker'"
      failures=$((failures + 1))
      return
      ;;
  esac
  local line command code
  for line in "$@"; do
    [ -z "${line// /}" ] && continue
    command=$line
    [ -n "$server_pid" ] && command=${command//127.0.0.1:50000/127.0.0.1:$port}
    (cd "$scratch" && timeout 120 bash -c "$command") >"$scratch/out" 2>&1
    code=$?
    if [ $code -eq 0 ] || { [ $code -eq 3 ] && [[ "$line" =~ ^build/bin/kme\ (check|balance)\  ]]; }; then
      echo "ok   $line"
    else
      echo "FAIL (exit $code) README.md:$at: $line"
      sed 's/^/     | /' "$scratch/out" | head -20
      failures=$((failures + 1))
    fi
  done
  stop_server
}

# the blocks, each with the marker before it
marker="" in_block=0 start=0 number=0 pending_marker="" lines=()
while IFS= read -r text || [ -n "$text" ]; do
  number=$((number + 1))
  if [ $in_block -eq 1 ]; then
    if [ "$text" = '```' ]; then
      in_block=0
      blocks=$((blocks + 1))
      if [ -z "$marker" ]; then
        echo "FAIL: README.md:$start: a sh block without a <!-- snippet: ... --> marker before it"
        failures=$((failures + 1))
      else
        run_block "$marker" "$start" "${lines[@]}"
      fi
    else
      lines+=("$text")
    fi
    continue
  fi
  if [[ "$text" =~ ^\<!--\ snippet:\ (.*)\ --\>$ ]]; then
    pending_marker=${BASH_REMATCH[1]}
    continue
  fi
  if [[ "$text" =~ ^\`\`\`(sh|bash|shell|console)$ ]]; then
    in_block=1 start=$number lines=() marker=$pending_marker
  fi
  [ -n "${text// /}" ] && pending_marker=""
done <"$readme"

echo "$blocks sh blocks in README.md, $failures failures"
[ "$blocks" -gt 0 ] && [ $failures -eq 0 ]
