#!/usr/bin/env bash
# `make bench` (memory): peak resident memory of graphs/animate.yaml at 48
# and 480 frames with the models cached, and the in-memory value layer
# against --mem-limit 256M at 480 frames.
#
# The models (captures, bilinear model, VAE, WEN) are trained once into a
# cache kept between benches ($FURROW_BENCH_CACHE, default
# BUILD/bench-cache/animate; the first bench spends ~10 minutes there). Each
# measurement runs on a hard-linked copy of it (entries are never changed in
# place, so the copy costs nothing and the frames are computed every time),
# in its own process: its peak is its own (run.json's memory record, from
# getrusage). The frame count is set by the animation's hold and transition
# (6 keyframes: 6 holds and 5 transitions).
#
#   bench/animate_memory.sh [BUILD] [JOBS]
set -euo pipefail
build=${1:-build}
jobs=${2:-2}
furrow=$(cd "$build/bin" && pwd)/furrow
here=$(cd "$(dirname "$0")/.." && pwd)
models=${FURROW_BENCH_CACHE:-$(cd "$build" && pwd)/bench-cache/animate}
work=$(mktemp -d /tmp/furrow-memory-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
graph=$here/graphs/animate.yaml

echo "animate memory: training or finding the models in $models"
"$furrow" run "$graph" --cache "$models" --out "$work/warm" --jobs "$jobs" --quiet --set transition=0 --set hold=1 \
  > "$work/warm.log" 2>&1 || { tail -20 "$work/warm.log"; exit 1; }

# run.json -> "frames peak_rss layer_peak layer_limit" (frames: frame_images's)
record() {
  python3 - "$1" <<'PY'
import json, sys
run = json.load(open(sys.argv[1]))
frames = next((n.get("frames", "?") for n in run["nodes"] if n["id"] == "frame_images"), "?")
m = run["memory"]
print(frames, m["peak_rss_bytes"], m["layer_peak_bytes"], m["layer_limit_bytes"])
PY
}
mib() { awk "BEGIN{printf \"%.0f\", $1 / 1048576}"; }

# measure NAME HOLD TRANSITION [furrow args...]: prints frames, seconds, peak RSS, layer peak
measure() {
  local name=$1 hold=$2 transition=$3
  shift 3
  rm -rf "$work/cache" "$work/$name"
  mkdir -p "$work/cache"
  for d in objects recipes work; do [ -d "$models/$d" ] && cp -al "$models/$d" "$work/cache/$d"; done
  local t0 t1
  t0=$(date +%s.%N)
  "$furrow" run "$graph" --cache "$work/cache" --out "$work/$name" --jobs "$jobs" --quiet \
    --set hold="$hold" --set transition="$transition" "$@" > "$work/$name.log" 2>&1 || { tail -20 "$work/$name.log"; exit 1; }
  t1=$(date +%s.%N)
  local frames rss layer limit
  read -r frames rss layer limit < <(record "$work/$name/run.json")
  printf "  %-26s %5s frames  %7.1f s  peak RSS %6s MiB  in-memory layer peak %5s MiB of %s MiB\n" "$name" "$frames" \
    "$(awk "BEGIN{print $t1 - $t0}")" "$(mib "$rss")" "$(mib "$layer")" "$(mib "$limit")"
  echo "$rss" > "$work/$name.rss"
  echo "$layer $limit" > "$work/$name.layer"
}

echo "animate memory (graphs/animate.yaml, models cached, --jobs $jobs; frames computed each run):"
measure "48 frames" 3 6
measure "480 frames" 30 60
measure "480 frames, --mem-limit 256M" 30 60 --mem-limit 256M
a=$(cat "$work/48 frames.rss") b=$(cat "$work/480 frames.rss")
read -r layer limit < "$work/480 frames, --mem-limit 256M.layer"
awk -v a="$a" -v b="$b" -v l="$layer" -v m="$limit" 'BEGIN{
  printf "  480 / 48 frames peak RSS: %.2f (target: within 20%%, both <= 1024 MiB: %s)\n", b / a,
    (b / a <= 1.2 && a / b <= 1.2 && a <= 1073741824 && b <= 1073741824) ? "met" : "NOT met";
  printf "  --mem-limit 256M: the in-memory layer peaked at %.0f MiB (%s)\n", l / 1048576, l <= m ? "under it" : "OVER it"}'
