#!/bin/sh
# Lists every function longer than LIMIT lines (default 80) in the project's
# non-test C++ (base graph nodes plugins runner bench), from universal-ctags'
# start and end lines, and exits 1 if there is one: code to live in keeps
# functions a screen long. Exit 77 (ctest: skipped) without ctags.
#
#   scripts/check-function-length.sh [ROOT [LIMIT [DIR...]]]
#   scripts/check-function-length.sh --self-test    # it finds an 81-line function and passes an 80-line one
set -eu
if [ "${1:-}" = "--self-test" ]; then
  dir=$(mktemp -d)
  trap 'rm -rf "$dir"' EXIT
  mkdir "$dir/src"
  for n in 80 81; do
    {
      echo "int f$n(int x) {"
      i=2
      while [ $i -lt $n ]; do echo "  x += $i;"; i=$((i + 1)); done
      echo "  return x; }"
    } > "$dir/src/f$n.cpp"
  done
  out=$("$0" "$dir" 80 src) && { echo "self-test: an 81-line function passed"; exit 1; }
  [ $? -eq 77 ] && exit 77
  echo "$out" | grep -q "f81" || { echo "self-test: f81 not named: $out"; exit 1; }
  echo "$out" | grep -q "f80" && { echo "self-test: f80 (80 lines) named: $out"; exit 1; }
  echo "self-test: f81 found, f80 passed"
  exit 0
fi
root=${1:-$(dirname "$0")/..}
limit=${2:-80}
[ $# -gt 2 ] && shift 2 || set -- base graph nodes plugins runner bench
command -v ctags > /dev/null || { echo "ctags (universal-ctags) is not installed: skipped"; exit 77; }
cd "$root"
long=$(ctags -R --languages=C++ --kinds-c++=f --fields=+ne -f - "$@" 2>/dev/null | awk -F'\t' -v limit="$limit" '
  { ln = 0; en = 0
    for (i = 4; i <= NF; i++) { if ($i ~ /^line:/) ln = substr($i, 6) + 0; if ($i ~ /^end:/) en = substr($i, 5) + 0 }
    if (ln && en && en - ln + 1 > limit && $1 !~ /^__anon/) printf "%d lines  %s:%d  %s\n", en - ln + 1, $2, ln, $1 }' | sort -rn)
if [ -n "$long" ]; then
  echo "functions over $limit lines (split them into parts with one job each):"
  echo "$long"
  exit 1
fi
echo "no function over $limit lines in $*"
