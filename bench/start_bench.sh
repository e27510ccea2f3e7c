#!/usr/bin/env bash
# `make bench` (start-up): what a user waits for before anything is
# computed, each the median of 10 wall times:
#  - furrow validate graphs/examples/tour.yaml;
#  - a warm rerun of the tour (everything cached: plan, presence checks,
#    exports, run.json and the run page);
#  - as the reference line, the same machine's GNU make on a no-op: a
#    Makefile of 200 up-to-date targets (a graph's worth), and of one.
# Target (issue 19): validate and the warm rerun each <= 0.15 s.
#
#   bench/start_bench.sh [BUILD]
set -euo pipefail
build=${1:-build}
furrow=$(cd "$build/bin" && pwd)/furrow
here=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d /tmp/furrow-start-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
cd "$work"

# median of 10 wall times of "$@", in seconds
median10() {
  local times=()
  for _ in 1 2 3 4 5 6 7 8 9 10; do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" > /dev/null 2>&1
    t1=$(date +%s.%N)
    times+=("$(awk "BEGIN{print $t1 - $t0}")")
  done
  printf "%s\n" "${times[@]}" | sort -g | awk '{v[NR]=$1} END{printf "%.3f", (v[5] + v[6]) / 2}'
}

tour=$here/graphs/examples/tour.yaml
"$furrow" run "$tour" --out "$work/out" --cache "$work/cache" > "$work/cold.log" 2>&1 || { tail "$work/cold.log"; exit 1; }

{
  echo "all: $(seq -f 't%g' 1 200 | tr '\n' ' ')"
  for i in $(seq 1 200); do printf 't%d: src\n\ttouch t%d\n' "$i" "$i"; done
} > many.mk
printf 'all: t1\nt1: src\n\ttouch t1\n' > one.mk
touch src && make -s -f many.mk && make -s -f one.mk

validate=$(median10 "$furrow" validate "$tour")
warm=$(median10 "$furrow" run "$tour" --out "$work/out" --cache "$work/cache")
make200=$(median10 make -s -f many.mk)
make1=$(median10 make -s -f one.mk)
echo "start-up (median of 10 wall times; target <= 0.15 s):"
printf "  furrow validate tour.yaml          %s s\n" "$validate"
printf "  furrow run tour.yaml, all cached   %s s\n" "$warm"
printf "  GNU make, 200 targets up to date   %s s   (reference)\n" "$make200"
printf "  GNU make, 1 target up to date      %s s   (reference)\n" "$make1"
