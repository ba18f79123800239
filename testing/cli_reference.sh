#!/usr/bin/env bash
# docs/cli.md is what the programs print for --help, every option of every command: regenerated
# from this build and compared.  usage: cli_reference.sh SOURCE_DIR BUILD_DIR
set -u
src=$1 build=$2
tmp=$(mktemp)
trap 'rm -f "$tmp" "$tmp.tmp"' EXIT
bash "$src/tools/cli-reference.sh" "$build" "$tmp" > /dev/null || { echo "tools/cli-reference.sh failed"; exit 1; }
if ! diff -u "$src/docs/cli.md" "$tmp"; then
  echo "docs/cli.md is not what the programs print for --help: run tools/cli-reference.sh and commit docs/cli.md"
  exit 1
fi
echo "docs/cli.md matches the --help of $(grep -c '^## ' "$tmp") programs and commands"
