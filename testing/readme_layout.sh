#!/usr/bin/env bash
# The README's layout table names every top-level folder of the source tree (build folders aside),
# and nothing that is not there.  usage: readme_layout.sh SOURCE_DIR
set -u
src=$1
readme="$src/README.md"
table=$(sed -n '/^## Layout/,/^## /p' "$readme")
status=0
for dir in "$src"/*/; do
  name=$(basename "$dir")
  case "$name" in build*) continue ;; esac
  grep -q "^| \`$name/\` |" <<< "$table" || { echo "README's layout table does not name $name/"; status=1; }
done
while read -r name; do
  [ -d "$src/$name" ] || { echo "README's layout table names $name/, which is not in the tree"; status=1; }
done < <(sed -n 's/^| `\([^`/]*\)\/` |.*/\1/p' <<< "$table")
exit $status
