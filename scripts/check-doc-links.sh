#!/bin/sh
# Every relative link in README.md, CHANGELOG.md, graphs/README.md and
# docs/ (markdown `[text](path)` and `](path#anchor)`) names a file or folder
# that is there: docs a newcomer walks do not lead nowhere after a move.
# Exit 1 listing the broken ones.
#
#   scripts/check-doc-links.sh [ROOT]
set -eu
root=${1:-$(dirname "$0")/..}
cd "$root"
broken=""
for f in README.md CHANGELOG.md graphs/README.md $(find docs -name '*.md' | sort); do
  dir=$(dirname "$f")
  for target in $(grep -o '](\([^)# ]*\)[)#]' "$f" | sed 's/^](//; s/[)#]$//' | grep -v '^[a-z]*:' | grep -v '^$'); do
    [ -e "$dir/$target" ] || broken="$broken
$f: $target"
  done
done
if [ -n "$broken" ]; then
  echo "links to nothing:$broken"
  exit 1
fi
echo "every relative link in the README, CHANGELOG and docs resolves"
