#!/bin/sh
# docs/nodes.md is what scripts/node-reference.sh writes from this build's
# `furrow describe`: exit 1 with the difference (and how to regenerate) if not.
#
#   scripts/check-node-reference.sh build/bin/furrow
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
now=$(mktemp)
trap 'rm -f "$now"' EXIT
"$root/scripts/node-reference.sh" "$1" > "$now"
if ! diff -u "$root/docs/nodes.md" "$now"; then
  echo "docs/nodes.md is not what the code declares; regenerate: scripts/node-reference.sh build/bin/furrow > docs/nodes.md"
  exit 1
fi
echo "docs/nodes.md matches furrow describe for every node type"
# Each built-in type is declared in its namespace's adapter folder
# (nodes/adapters/<namespace>/) or in a module; a plugin's in its plugin.
misplaced=$(awk '/^## /{t=$2} /^Source: /{s=$2; gsub(/[\[\]`]/, "", s); sub(/\(.*/, "", s); ns=t; sub(/\..*/, "", ns);
  if (s !~ "^nodes/adapters/" ns "/" && s !~ "^nodes/modules/" && s !~ "^plugins/") print t " in " s}' "$root/docs/nodes.md")
if [ -n "$misplaced" ]; then
  echo "node types declared outside their namespace's folder (nodes/adapters/<namespace>/):"
  echo "$misplaced"
  exit 1
fi
echo "every built-in node type is declared in nodes/adapters/<its namespace>/ or a module"
