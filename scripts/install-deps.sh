#!/usr/bin/env bash
# Installs the Debian packages listed in deps/debian-packages.txt (or in the
# list files given as arguments, e.g. deps/debian-packages-fuzz.txt) that are missing.
# As root it runs apt-get (update first: a fresh machine has no package lists);
# otherwise it prints the exact command and stops, so nothing is half-installed.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
lists=("$@")
[ ${#lists[@]} -eq 0 ] && lists=("$here/deps/debian-packages.txt")
missing=()
for list in "${lists[@]}"; do
  while read -r pkg; do
    pkg=${pkg%%#*}; pkg=$(echo "$pkg" | xargs)
    [ -z "$pkg" ] && continue
    status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
    [[ "$status" == *"install ok installed"* ]] || missing+=("$pkg")
  done < "$list"
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "furrow: missing Debian packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "furrow: run this as root, then run make again:"
  echo "  apt-get update && apt-get install -y --no-install-recommends ${missing[*]}"
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends "${missing[@]}"
