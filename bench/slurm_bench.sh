#!/usr/bin/env bash
# `make bench`: what the Slurm executor costs on the local one-node cluster
# (scripts/local-slurm.sh, started and stopped here with its own folder):
#  - per job: submit to finish of trivial nodes, one job each, against the
#    same graph run locally;
#  - a CPU-bound 48-frame foreach as 1, 2 and 4 array tasks (48, 24, 12
#    frames a task) next to the local run at --jobs 1 and 2.
# Wall times from `date`, each the median of 3 on a cold cache. The machine
# has 2 cores: 4 tasks cannot beat 2.
set -euo pipefail
build=${1:-build}
furrow=$(cd "$build/bin" && pwd)/furrow
plugin=$(cd "$build/test-plugins" && pwd)/furrow_test_nodes.so
here=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d /tmp/furrow-slurm-bench.XXXXXX)
chmod 0755 "$work"  # munged (user munge) must reach the cluster folder inside
export FURROW_SLURM_DIR=$work/cluster FURROW_SLURM_PORT=$((20000 + 2 * ($$ % 10000)))
if ! "$here/scripts/local-slurm.sh" start > "$work/start.log" 2>&1; then
  echo "slurm bench: skipped, no local cluster: $(tail -2 "$work/start.log")"
  rm -rf "$work"
  exit 0
fi
trap '"$here/scripts/local-slurm.sh" stop >/dev/null 2>&1; rm -rf "$work"' EXIT
export SLURM_CONF=$FURROW_SLURM_DIR/slurm.conf
cd "$work"

now() { date +%s.%N; }
calc() { awk "BEGIN{print $1}"; }
# median of three runs of "$@" (each on a fresh cache), in seconds
timed() {
  local ts=()
  for r in 1 2 3; do
    rm -rf c o
    local t0 t1
    t0=$(now)
    "$@" --cache c --out o --quiet > run.log 2>&1 || { echo "failed: $*" >&2; tail -5 run.log >&2; exit 1; }
    t1=$(now)
    ts+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN{print b-a}')")
  done
  printf '%s\n' "${ts[@]}" | sort -n | sed -n 2p
}

{
  echo "nodes:"
  for i in 1 2 3 4 5 6 7 8; do echo "  t$i: {type: test.sleep, params: {seconds: 0.00$i}}"; done
  echo "outputs:"
  for i in 1 2 3 4 5 6 7 8; do echo "  t$i: t$i.y"; done
} > trivial.yaml
cat > one.yaml <<'YAML'
nodes:
  t: {type: test.sleep, params: {seconds: 0.001}}
outputs:
  t: t.y
YAML
cat > frames.yaml <<'YAML'
vars: {work: 25000000}
nodes:
  n: {type: seq.range, params: {count: 48}}
  burn: {type: test.square, foreach: x, in: {x: n.values}, params: {work: "${work}"}}
  total: {type: seq.length, in: {frames: burn.y}}
outputs:
  total: total.count
YAML

P="--plugin $plugin"
echo "Slurm executor on the local one-node cluster ($(nproc) CPUs; $(uptime | sed 's/.*load/load/'))"
l1=$(timed "$furrow" run one.yaml $P)
s1=$(timed "$furrow" run one.yaml $P --executor slurm --poll 0.2)
l8=$(timed "$furrow" run trivial.yaml $P)
s8=$(timed "$furrow" run trivial.yaml $P --executor slurm --poll 0.2)
printf 'one trivial node (1 job):           local %.2f s, slurm %.2f s: %.2f s per job\n' "$l1" "$s1" "$(calc "$s1 - $l1")"
printf '8 independent trivial nodes (8 jobs): local %.2f s, slurm %.2f s: %.2f s per job, amortized\n' \
  "$l8" "$s8" "$(calc "($s8 - $l8) / 8")"
lj1=$(timed "$furrow" run frames.yaml $P -j 1)
lj2=$(timed "$furrow" run frames.yaml $P -j 2)
echo "48-frame CPU-bound foreach (each frame about 0.1 s of one core):"
printf '  local --jobs 1: %6.2f s\n  local --jobs 2: %6.2f s\n' "$lj1" "$lj2"
for tasks in 1 2 4; do
  t=$(timed "$furrow" run frames.yaml $P --executor slurm --frames-per-task $((48 / tasks)) --poll 0.2)
  printf '  slurm, %d task%s: %6.2f s  (%.2fx the local --jobs 1)\n' "$tasks" "$([ $tasks = 1 ] || echo s)" "$t" "$(calc "$t / $lj1")"
done
