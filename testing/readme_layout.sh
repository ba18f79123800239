#!/usr/bin/env bash
# The README's layout table names every top-level folder of the source tree (build folders aside),
# and nothing that is not there.  usage: readme_layout.sh SOURCE_DIR
set -u
src=$1
readme="$src/README.md"
table=$(sed -n '/^## Layout/,/^## /p' "$readme")
status=0
# the folders under version control (a clone), else those on disk but the build folders
if git -C "$src" rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  folders=$(git -C "$src" ls-files | sed -n 's|^\([^/.][^/]*\)/.*|\1|p' | sort -u)  # not hidden ones (.ci/)
else
  folders=$(for dir in "$src"/*/; do basename "$dir"; done | grep -v '^build')
fi
for name in $folders; do
  grep -q "^| \`$name/\` |" <<< "$table" || { echo "README's layout table does not name $name/"; status=1; }
done
while read -r name; do
  [ -d "$src/$name" ] || { echo "README's layout table names $name/, which is not in the tree"; status=1; }
done < <(sed -n 's/^| `\([^`/]*\)\/` |.*/\1/p' <<< "$table")
exit $status
