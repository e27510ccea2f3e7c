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
